//! Exponential fit of the history kernel's tail, van Hinsberg, ten Thije Boonkkamp & Clercx
//! (2011, J. Comput. Phys. 230:1465), coefficients as in anchors section 3:
//! `1/sqrt(t) ~ sum_i a_i sqrt(e/T_i) exp(-t/(2 T_i))` for `t >= t_win`, `T_i = t~_i t_win`.
//! Each term touches `1/sqrt(t)` at `t = T_i`.

/// `t~_i`, in units of the window length.
pub const TAIL_TIMES: [f64; 10] = [0.1, 0.3, 1.0, 3.0, 10.0, 40.0, 190.0, 1000.0, 6500.0, 50000.0];
/// `a_i`.
pub const TAIL_COEFFICIENTS: [f64; 10] = [
    0.23477481312586,
    0.28549576238194,
    0.28479416718255,
    0.26149775537574,
    0.32056200511938,
    0.35354490689146,
    0.39635904496921,
    0.42253908596514,
    0.48317384225265,
    0.63661146557001,
];

/// The fitted kernel at `t` [s] for window length `t_win` [s], approximating `1/sqrt(t)`.
pub fn tail_kernel(t: f64, t_win: f64) -> f64 {
    TAIL_TIMES
        .iter()
        .zip(TAIL_COEFFICIENTS)
        .map(|(&tt, a)| {
            let ti = tt * t_win;
            a * (std::f64::consts::E / ti).sqrt() * (-t / (2.0 * ti)).exp()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_fit_follows_inverse_square_root_over_four_decades() {
        // Measured accuracy of the ten-term fit: 0.1 % up to 30 t_win, 0.6 % at 100, 3.4 % at
        // 1000, 10 % at 1e4 (where the kernel is already 1 % of its value at t_win).
        for (t, tol) in
            [(1.0, 1e-3), (2.0, 1e-3), (5.0, 1e-3), (30.0, 1.2e-3), (100.0, 6e-3), (1000.0, 3.5e-2), (1e4, 0.11)]
        {
            let ratio = tail_kernel(t, 1.0) * t.sqrt();
            assert!((ratio - 1.0).abs() < tol, "t/t_win = {t}: ratio {ratio}");
        }
    }
}
