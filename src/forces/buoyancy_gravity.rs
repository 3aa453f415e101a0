//! Gravity and buoyancy combined.

use crate::math::{Vec3, sphere_volume};

/// Net weight `F_bg = V_p (rho_p - rho_f) g` [N] of a sphere of `diameter` [m], density
/// `rho_p` [kg/m^3], in fluid of density `rho_f` [kg/m^3], under gravity `g` [m/s^2] given as a
/// vector (pointing down). Supplement eq. 7, which writes `-V_p (rho_s - rho_f) g` with `g`
/// measured upward; the vector form here carries the sign itself.
///
/// Buoyancy here is the hydrostatic pressure force. Fluid fields therefore report only the
/// non-hydrostatic pressure gradient, so that the pressure-gradient force (eq. 5) does not count
/// buoyancy twice.
pub fn buoyancy_gravity(diameter: f64, rho_p: f64, rho_f: f64, g: Vec3) -> Vec3 {
    g * (sphere_volume(diameter) * (rho_p - rho_f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neutrally_buoyant_grain_feels_no_net_weight_and_quartz_sinks() {
        let g = Vec3::new(0.0, 0.0, -9.81);
        assert_eq!(buoyancy_gravity(5e-4, 998.2, 998.2, g), Vec3::zeros());
        let f = buoyancy_gravity(5e-4, 2650.0, 998.2, g);
        let expected = -9.81 * std::f64::consts::PI / 6.0 * 1.25e-10 * (2650.0 - 998.2);
        assert!((f.z / expected - 1.0).abs() < 1e-14 && f.x == 0.0 && f.y == 0.0);
    }
}
