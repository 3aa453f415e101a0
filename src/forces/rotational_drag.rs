//! Viscous torque on a sphere spinning relative to the fluid's local rotation.

use crate::math::Vec3;
use std::f64::consts::PI;

/// Stokes rotational drag coefficient `pi mu D^3` [N m s] (Lamb 1932; `8 pi mu a^3`): the torque
/// is `T = pi mu D^3 (omega/2 - Omega_p)`, with `omega` the fluid vorticity [1/s] and `Omega_p`
/// the particle spin [rad/s]. Valid for `Re_omega = |Omega| D^2/nu` below about 10; it lets spin
/// relax toward half the vorticity in a time `rho_p D^2/(60 mu)`.
pub fn rotational_drag_coefficient(diameter: f64, rho: f64, nu: f64) -> f64 {
    PI * rho * nu * diameter.powi(3)
}

/// The torque [N m] itself.
pub fn rotational_drag_torque(diameter: f64, rho: f64, nu: f64, vorticity: Vec3, spin: Vec3) -> Vec3 {
    (vorticity * 0.5 - spin) * rotational_drag_coefficient(diameter, rho, nu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_vanishes_at_half_the_vorticity_and_opposes_excess_spin() {
        let w = Vec3::new(0.0, 4.0, 0.0);
        assert_eq!(rotational_drag_torque(1e-3, 1000.0, 1e-6, w, w * 0.5), Vec3::zeros());
        let t = rotational_drag_torque(1e-3, 1000.0, 1e-6, Vec3::zeros(), Vec3::new(0.0, 0.0, 10.0));
        assert!((t.z + 10.0 * PI * 1e-3 * 1e-9).abs() < 1e-22);
    }
}
