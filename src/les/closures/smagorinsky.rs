//! Smagorinsky eddy viscosity with van Driest wall damping:
//! `nu_t = (C_s Delta (1 - exp(-z+/A+)))^2 |S|`, `|S| = sqrt(2 S_ij S_ij)`.
//! Smagorinsky (1963, Mon. Weather Rev. 91:99); damping after van Driest (1956, J. Aeronaut.
//! Sci. 23:1007), A+ = 25; C_s = 0.1 as Deardorff (1970, J. Fluid Mech. 41:453) found for channel
//! flow (0.17 is the isotropic-turbulence value and over-damps a channel).

use nalgebra::Matrix3;

/// Default Smagorinsky constant C_s (dimensionless).
pub const SMAGORINSKY_CONSTANT: f64 = 0.1;
/// Default van Driest damping constant A+ (dimensionless).
pub const VAN_DRIEST_A_PLUS: f64 = 25.0;

/// Eddy viscosity [m^2/s] for the gradient tensor `g` [1/s], filter width `delta` [m], constant
/// `cs`, wall distance in wall units `z_plus` (infinite away from walls) and damping `a_plus`.
#[inline(always)]
pub fn smagorinsky_van_driest(g: &Matrix3<f64>, delta: f64, cs: f64, z_plus: f64, a_plus: f64) -> f64 {
    let s = 0.5 * (g + g.transpose());
    let s_mag = (2.0 * s.component_mul(&s).sum()).sqrt();
    let damping = 1.0 - (-z_plus / a_plus).exp();
    let l = cs * delta * damping;
    l * l * s_mag
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smagorinsky_vanishes_in_uniform_flow() {
        assert_eq!(smagorinsky_van_driest(&Matrix3::zeros(), 1e-3, 0.1, f64::INFINITY, 25.0), 0.0);
    }

    #[test]
    fn smagorinsky_in_simple_shear_is_cs_delta_squared_times_shear_rate() {
        // du/dz = gamma: |S| = gamma.
        let gamma = 40.0;
        let g = Matrix3::new(0.0, 0.0, gamma, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (delta, cs): (f64, f64) = (2e-3, 0.1);
        let expected = (cs * delta).powi(2) * gamma;
        let got = smagorinsky_van_driest(&g, delta, cs, f64::INFINITY, 25.0);
        assert!((got / expected - 1.0).abs() < 1e-14, "{got} vs {expected}");
        // Van Driest: at z+ = A+ the length scale is (1 - 1/e) of the undamped one.
        let damped = smagorinsky_van_driest(&g, delta, cs, 25.0, 25.0);
        let ratio = (1.0 - (-1.0f64).exp()).powi(2);
        assert!((damped / expected - ratio).abs() < 1e-14, "{}", damped / expected);
        // And nu_t -> 0 as z+^2 at the wall.
        let near = smagorinsky_van_driest(&g, delta, cs, 1e-4, 25.0);
        assert!((near / expected / (1e-4f64 / 25.0).powi(2) - 1.0).abs() < 1e-4);
    }
}
