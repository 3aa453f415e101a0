//! Tridiagonal systems (Thomas algorithm).

/// Solves `a_k x_{k-1} + b_k x_k + c_k x_{k+1} = d_k` for k = 0..n in place of `d`, with `a_0`
/// and `c_{n-1}` ignored. `scratch` holds n values. Stable for diagonally dominant systems, which
/// the Poisson rows are (weakly, at the zero wavenumber, where the caller pins one value).
pub fn solve_tridiagonal<T>(a: &[f64], b: &[f64], c: &[f64], d: &mut [T], scratch: &mut [f64])
where
    T: Copy + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let n = d.len();
    scratch[0] = c[0] / b[0];
    d[0] = d[0] * (1.0 / b[0]);
    for k in 1..n {
        let m = 1.0 / (b[k] - a[k] * scratch[k - 1]);
        scratch[k] = c[k] * m;
        d[k] = (d[k] - d[k - 1] * a[k]) * m;
    }
    for k in (0..n - 1).rev() {
        d[k] = d[k] - d[k + 1] * scratch[k];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thomas_solves_a_diagonally_dominant_system_to_round_off() {
        let n = 50;
        let a: Vec<f64> = (0..n).map(|k| 1.0 + 0.01 * k as f64).collect();
        let c: Vec<f64> = (0..n).map(|k| 0.5 - 0.003 * k as f64).collect();
        let b: Vec<f64> = (0..n).map(|k| -3.0 - 0.02 * k as f64).collect();
        let x: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
        let mut d: Vec<f64> = (0..n)
            .map(|k| {
                b[k] * x[k] + if k > 0 { a[k] * x[k - 1] } else { 0.0 } + if k + 1 < n { c[k] * x[k + 1] } else { 0.0 }
            })
            .collect();
        solve_tridiagonal(&a, &b, &c, &mut d, &mut vec![0.0; n]);
        let err = d.iter().zip(&x).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(err < 1e-14, "{err}");
    }
}
