//! Force of the fluid's deviatoric stress, supplement eq. 6.
//!
//! The supplement prints `-V_p div tau`. With `tau` the fluid's own deviatoric stress (viscous,
//! plus subgrid or turbulent stress for filtered or mean flows), the fluid momentum equation is
//! `rho DU/Dt = -grad p + div tau`, and the undisturbed-flow force on the displaced volume is
//! `V_p (-grad p + div tau)` (Maxey & Riley 1983): the sign is `+V_p div tau`. The test below shows
//! the consequence: with this sign a neutrally buoyant particle follows any flow.

use crate::math::{Vec3, sphere_volume};

/// `V_p div tau` [N] for a sphere of `diameter` [m], with `stress_divergence` [Pa/m].
pub fn viscous_stress_force(diameter: f64, stress_divergence: Vec3) -> Vec3 {
    stress_divergence * sphere_volume(diameter)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::pressure_gradient::pressure_gradient_force;

    #[test]
    fn pressure_and_stress_forces_equal_displaced_fluid_mass_times_fluid_acceleration() {
        // Any flow with rho DU/Dt = -grad p + div tau: the two forces sum to rho V DU/Dt.
        let (rho, d) = (998.2, 2e-3);
        let grad_p = Vec3::new(12.0, -3.0, 0.5);
        let div_tau = Vec3::new(-2.0, 4.0, 1.0);
        let dudt = (-grad_p + div_tau) / rho;
        let sum = pressure_gradient_force(d, grad_p) + viscous_stress_force(d, div_tau);
        assert!((sum - dudt * (rho * sphere_volume(d))).norm() < 1e-18);
    }
}
