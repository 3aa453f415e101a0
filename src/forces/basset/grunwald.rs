//! Grünwald–Letnikov weights of the semi-integral (supplement eqs. 18–21).

/// `Gamma(x + 1/2)/Gamma(x + 1)` by Stirling's formula, supplement eq. 21.
pub fn stirling_ratio(x: f64) -> f64 {
    (0.5 + x * (x + 0.5).ln() - (x + 0.5) * (x + 1.0).ln()).exp()
}

/// Exact `Gamma(k + 1/2)/Gamma(k + 1)` for k = 0..n, by the recurrence
/// `c_0 = sqrt(pi)`, `c_k = c_{k-1} (k - 1/2)/k` (anchors section 3): no Gamma function is ever
/// evaluated, so nothing overflows, and the relative rounding error grows only like `k eps`.
pub fn exact_weight_table(n: usize) -> Vec<f64> {
    let mut c = Vec::with_capacity(n);
    let mut w = std::f64::consts::PI.sqrt();
    for k in 0..n {
        if k > 0 {
            w *= (k as f64 - 0.5) / k as f64;
        }
        c.push(w);
    }
    c
}

/// The integral `int_0^t g(tau)/sqrt(t - tau) dtau = Gamma(1/2) D^-1/2 g(t)` by the
/// Grünwald–Letnikov series of eq. 19 with `N` terms: `h^1/2 sum_{k<N} c_k g(t - k h)`,
/// `h = t/N`, with weights `c_k` from `weight(k)`.
pub fn grunwald_semi_integral(g: impl Fn(f64) -> f64, t: f64, n: usize, weight: impl Fn(usize) -> f64) -> f64 {
    let h = t / n as f64;
    h.sqrt() * (0..n).map(|k| weight(k) * g(t - k as f64 * h)).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn supplement_figure_1_reproduced_stirling_and_exact_weights() {
        // f = t^3/3, f' = t^2: int_0^1 tau^2/sqrt(1 - tau) dtau = 16/15 (anchors section 3).
        let exact = 16.0 / 15.0;
        let table =
            [(10, 6.29e-2, 2.23e-2), (100, 6.25e-3, -7.16e-3), (1000, 6.25e-4, -3.64e-3), (10_000, 6.25e-5, -1.29e-3)];
        println!("{:>6} {:>12} {:>12}   (relative error)", "N", "exact w", "Stirling w");
        for (n, want_exact, want_stirling) in table {
            let weights = exact_weight_table(n);
            let e = grunwald_semi_integral(|t| t * t, 1.0, n, |k| weights[k]) / exact - 1.0;
            let s = grunwald_semi_integral(|t| t * t, 1.0, n, |k| stirling_ratio(k as f64)) / exact - 1.0;
            println!("{n:>6} {e:>12.3e} {s:>12.3e}");
            assert!((e / want_exact - 1.0).abs() < 5e-3, "N {n}: exact-weight error {e}");
            assert!((s / want_stirling - 1.0).abs() < 5e-3, "N {n}: Stirling error {s}");
        }
        // The supplement's claim: Stirling errs by less than 0.5 % at N = 1000.
        let s1000 = grunwald_semi_integral(|t| t * t, 1.0, 1000, |k| stirling_ratio(k as f64)) / exact - 1.0;
        assert!(s1000.abs() < 5e-3);
    }

    #[test]
    fn exact_weights_at_a_million_steps_are_finite_and_match_the_asymptotic_series() {
        // Gamma(k+1/2)/Gamma(k+1) = k^-1/2 (1 - 1/(8k) + 1/(128 k^2) + ...).
        let c = exact_weight_table(1_000_001);
        let k = 1.0e6f64;
        let asym = k.powf(-0.5) * (1.0 - 1.0 / (8.0 * k) + 1.0 / (128.0 * k * k));
        assert!(c.iter().all(|w| w.is_finite() && *w > 0.0));
        assert!((c[1_000_000] / asym - 1.0).abs() < 1e-11, "{}", c[1_000_000] / asym - 1.0);
        assert!((stirling_ratio(k) / asym - 1.0).abs() < 1e-6);
    }
}
