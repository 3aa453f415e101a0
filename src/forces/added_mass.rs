//! Added mass (Auton, Hunt & Prud'homme 1988), supplement eq. 16:
//! `F_am = C_m rho_f V_p (DU_f/Dt - du_p/dt)`, with `C_m = 1/2` for a sphere.
//!
//! The force depends on the particle's own acceleration, so an explicit evaluation is unstable
//! for light particles (it lags by a step and over-corrects when `C_m rho_f > rho_p`). The
//! `-C_m rho_f V_p du_p/dt` part is therefore moved to the left-hand side as extra inertia
//! ([`added_mass`]), and only the fluid-acceleration part ([`added_mass_fluid_force`]) is a force.
//! Together they are eq. 16 exactly.

use crate::math::{Vec3, sphere_volume};

/// Default added-mass coefficient of a sphere (potential flow), dimensionless.
pub const SPHERE_ADDED_MASS_COEFFICIENT: f64 = 0.5;

/// The inertia `C_m rho_f V_p` [kg] that eq. 16 adds to the particle's own mass.
pub fn added_mass(coefficient: f64, rho_f: f64, diameter: f64) -> f64 {
    coefficient * rho_f * sphere_volume(diameter)
}

/// The fluid-acceleration part of eq. 16, `C_m rho_f V_p DU_f/Dt` [N], with the material
/// derivative `DU_f/Dt` [m/s^2] of the fluid at the particle.
pub fn added_mass_fluid_force(coefficient: f64, rho_f: f64, diameter: f64, fluid_material_derivative: Vec3) -> Vec3 {
    fluid_material_derivative * added_mass(coefficient, rho_f, diameter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_form_equals_eq16_for_any_accelerations() {
        // (m_p + m_a) a_p = F + m_a A  <=>  m_p a_p = F + m_a (A - a_p), which is eq. 16.
        let (cm, rho, d) = (0.5, 998.2, 5e-4);
        let fluid_acc = Vec3::new(0.3, -1.2, 2.0);
        let particle_acc = Vec3::new(-0.7, 0.1, 4.0);
        let eq16 = (fluid_acc - particle_acc) * (cm * rho * sphere_volume(d));
        let split = added_mass_fluid_force(cm, rho, d, fluid_acc) - particle_acc * added_mass(cm, rho, d);
        assert!((eq16 - split).norm() <= 1e-15 * eq16.norm());
    }
}
