//! Wall-adapting local eddy viscosity (Nicoud & Ducros 1999, Flow Turbul. Combust. 62:183):
//! `nu_t = (C_w Delta)^2 (Sd_ij Sd_ij)^(3/2) / ((S_ij S_ij)^(5/2) + (Sd_ij Sd_ij)^(5/4))`,
//! with `Sd_ij = (g2_ij + g2_ji)/2 - delta_ij g2_kk / 3` and `g2 = g g`. It vanishes in pure
//! shear and grows as the cube of the wall distance, so it needs no damping function.
//! C_w = 0.325, the value matching C_s = 0.1 through the paper's relation C_w^2 = 10.6 C_s^2.

use nalgebra::Matrix3;

/// Default WALE constant C_w (dimensionless).
pub const WALE_CONSTANT: f64 = 0.325;

/// Eddy viscosity [m^2/s] for the gradient tensor `g` [1/s], filter width `delta` [m] and
/// constant `cw`.
#[inline(always)]
pub fn wale(g: &Matrix3<f64>, delta: f64, cw: f64) -> f64 {
    let s = 0.5 * (g + g.transpose());
    let g2 = g * g;
    let mut sd = 0.5 * (g2 + g2.transpose());
    let trace = g2.trace() / 3.0;
    for i in 0..3 {
        sd[(i, i)] -= trace;
    }
    let ss = s.component_mul(&s).sum();
    let sdsd = sd.component_mul(&sd).sum();
    // Powers through square roots: powf costs several times more and this runs per cell.
    let sdsd_quarter = sdsd.sqrt().sqrt();
    let denominator = ss * ss * ss.sqrt() + sdsd * sdsd_quarter;
    if denominator == 0.0 {
        return 0.0;
    }
    (cw * delta).powi(2) * sdsd * sdsd.sqrt() / denominator
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wale_vanishes_in_uniform_flow_and_in_pure_shear() {
        assert_eq!(wale(&Matrix3::zeros(), 1e-3, WALE_CONSTANT), 0.0);
        let shear = Matrix3::new(0.0, 0.0, 35.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(wale(&shear, 1e-3, WALE_CONSTANT).abs() < 1e-20);
    }

    #[test]
    fn wale_in_solid_body_rotation_matches_the_closed_form() {
        // g antisymmetric (rotation rate Omega about z): S = 0, Sd = diag(-1, -1, 2) Omega^2 / 3,
        // Sd:Sd = 2 Omega^4 / 3, so nu_t = (C_w Delta)^2 (2/3)^(1/4) Omega.
        let omega = 12.0;
        let g = Matrix3::new(0.0, -omega, 0.0, omega, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (delta, cw): (f64, f64) = (1e-3, 0.5);
        let expected = (cw * delta).powi(2) * (2.0f64 / 3.0).powf(0.25) * omega;
        let got = wale(&g, delta, cw);
        assert!((got / expected - 1.0).abs() < 1e-13, "{got} vs {expected}");
    }
}
