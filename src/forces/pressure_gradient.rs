//! Pressure-gradient force, supplement eq. 5: `F = -V_p grad p` (Anderson & Jackson 1967).

use crate::math::{Vec3, sphere_volume};

/// `-V_p grad p` [N] for a sphere of `diameter` [m] in a non-hydrostatic pressure gradient
/// [Pa/m] (the hydrostatic part is buoyancy, eq. 7).
pub fn pressure_gradient_force(diameter: f64, pressure_gradient: Vec3) -> Vec3 {
    -pressure_gradient * sphere_volume(diameter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_gradient_force_points_down_the_gradient_with_displaced_volume() {
        let f = pressure_gradient_force(1e-3, Vec3::new(-100.0, 0.0, 0.0));
        assert!((f.x - 100.0 * std::f64::consts::PI / 6.0 * 1e-9).abs() < 1e-20 && f.y == 0.0 && f.z == 0.0);
    }
}
