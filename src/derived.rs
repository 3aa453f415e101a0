//! Derived quantities of a particle in a fluid, for `saltus check` and for tests.

use crate::forces::drag::{DragLaw, particle_reynolds, schiller_naumann_cd};

/// Stokes response time `tau_p = rho_p D^2 / (18 mu)` [s]; `mu = rho_f nu` [Pa s].
pub fn stokes_response_time(diameter: f64, rho_p: f64, rho_f: f64, nu: f64) -> f64 {
    rho_p * diameter * diameter / (18.0 * rho_f * nu)
}

/// Response time with added mass, `tau_A = (rho_p + C_m rho_f) D^2 / (18 mu)` [s].
pub fn added_mass_response_time(diameter: f64, rho_p: f64, rho_f: f64, nu: f64, c_m: f64) -> f64 {
    (rho_p + c_m * rho_f) * diameter * diameter / (18.0 * rho_f * nu)
}

/// Terminal settling speed [m/s] under `law`: the slip `w` at which the drag `beta(w) w` balances
/// the net weight `V_p |rho_p - rho_f| g`. Bisection, to relative 1e-14: the balance is monotone in
/// `w` for both laws.
pub fn terminal_velocity(law: DragLaw, diameter: f64, rho_p: f64, rho_f: f64, nu: f64, g: f64) -> f64 {
    let weight = crate::math::sphere_volume(diameter) * (rho_p - rho_f).abs() * g;
    let residual = |w: f64| law.beta(w, diameter, rho_f, nu) * w - weight;
    let mut hi = 1e-6;
    while residual(hi) < 0.0 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    while hi - lo > 1e-14 * hi {
        let mid = 0.5 * (lo + hi);
        if residual(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// Summary of one particle class settling in still fluid.
#[derive(Clone, Copy, Debug)]
pub struct Settling {
    /// Terminal speed [m/s].
    pub terminal_velocity: f64,
    /// Particle Reynolds number at terminal speed.
    pub terminal_reynolds: f64,
    /// Schiller–Naumann drag coefficient at terminal speed.
    pub terminal_cd: f64,
    /// Stokes response time [s].
    pub tau_p: f64,
}

pub fn settling(law: DragLaw, diameter: f64, rho_p: f64, rho_f: f64, nu: f64, g: f64) -> Settling {
    let w = terminal_velocity(law, diameter, rho_p, rho_f, nu, g);
    let re = particle_reynolds(w, diameter, nu);
    Settling {
        terminal_velocity: w,
        terminal_reynolds: re,
        terminal_cd: schiller_naumann_cd(re),
        tau_p: stokes_response_time(diameter, rho_p, rho_f, nu),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Anchors section 2: 0.5 mm quartz in 20 C water.
    const D: f64 = 5e-4;
    const RHO_P: f64 = 2650.0;
    const RHO_F: f64 = 998.2;
    const NU: f64 = 1.0016e-3 / 998.2;

    #[test]
    fn quartz_grain_settling_matches_anchor_values() {
        let s = settling(DragLaw::SchillerNaumann, D, RHO_P, RHO_F, NU, 9.81);
        assert!((s.terminal_velocity / 0.0785 - 1.0).abs() < 1e-3, "w_t {}", s.terminal_velocity);
        assert!((s.terminal_reynolds / 39.1 - 1.0).abs() < 2e-3, "Re_t {}", s.terminal_reynolds);
        assert!((s.terminal_cd / 1.756 - 1.0).abs() < 2e-3, "C_d {}", s.terminal_cd);
        assert!((s.tau_p / 36.75e-3 - 1.0).abs() < 1e-3, "tau_p {}", s.tau_p);
        let stokes = terminal_velocity(DragLaw::Stokes, D, RHO_P, RHO_F, NU, 9.81);
        assert!((stokes / 0.2246 - 1.0).abs() < 1e-3, "Stokes w_t {stokes}");
        let tau_a = added_mass_response_time(D, RHO_P, RHO_F, NU, 0.5);
        assert!((tau_a / 43.67e-3 - 1.0).abs() < 1e-3, "tau_A {tau_a}");
    }
}
