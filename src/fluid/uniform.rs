//! Spatially uniform flow, steady or time-varying.

use super::FluidSample;
use crate::math::Vec3;

/// `U(t) = U_0 + A t + U_a sin(2 pi f t)`: steady (`A = U_a = 0`), accelerating, or oscillating.
/// A uniform flow is accelerated only by a uniform pressure gradient: `grad p = -rho dU/dt`
/// (non-hydrostatic part), and `DU/Dt = dU/dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformHistory {
    /// Velocity at t = 0 (plus the oscillation's zero) [m/s].
    pub velocity: Vec3,
    /// Constant acceleration A [m/s^2].
    pub acceleration: Vec3,
    /// Oscillation amplitude U_a [m/s].
    pub oscillation_amplitude: Vec3,
    /// Oscillation frequency f [Hz].
    pub oscillation_frequency: f64,
    /// Fluid density [kg/m^3], for the pressure gradient.
    pub density: f64,
}

impl UniformHistory {
    pub fn steady(velocity: Vec3, density: f64) -> Self {
        Self {
            velocity,
            acceleration: Vec3::zeros(),
            oscillation_amplitude: Vec3::zeros(),
            oscillation_frequency: 0.0,
            density,
        }
    }

    pub fn sample(&self, t: f64) -> FluidSample {
        let phase = 2.0 * std::f64::consts::PI * self.oscillation_frequency;
        let velocity = self.velocity + self.acceleration * t + self.oscillation_amplitude * (phase * t).sin();
        let dudt = self.acceleration + self.oscillation_amplitude * (phase * (phase * t).cos());
        FluidSample {
            velocity,
            pressure_gradient: -dudt * self.density,
            material_derivative: dudt,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_flow_obeys_momentum_balance_and_its_acceleration_is_the_time_derivative() {
        let u = UniformHistory {
            velocity: Vec3::new(0.1, 0.0, 0.0),
            acceleration: Vec3::new(0.5, 0.0, -0.2),
            oscillation_amplitude: Vec3::new(0.0, 0.3, 0.0),
            oscillation_frequency: 2.0,
            density: 998.2,
        };
        for &t in &[0.0, 0.13, 1.7] {
            let s = u.sample(t);
            // rho DU/Dt = -grad p + div tau, with div tau = 0.
            assert!((s.material_derivative * 998.2 + s.pressure_gradient).norm() < 1e-12);
            let h = 1e-6;
            let fd = (u.sample(t + h).velocity - u.sample(t - h).velocity) / (2.0 * h);
            assert!((fd - s.material_derivative).norm() < 1e-7, "t {t}");
        }
    }
}
