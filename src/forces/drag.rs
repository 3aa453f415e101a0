//! Steady drag on a sphere.
//!
//! Every law is written as `F_d = beta (U_f - u_p)` with a linear drag coefficient `beta` [kg/s]
//! that depends on the slip speed only. That form is what the Crank–Nicolson update treats
//! implicitly (supplement eqs. 31–34), and it stays finite as the slip goes to zero, where the
//! quadratic form of eq. 2 would divide 0 by 0 through `C_d ~ 24/Re_p`.

use crate::math::Vec3;
use serde::Deserialize;
use std::f64::consts::PI;

/// Which steady-drag correlation a case uses.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum DragLaw {
    /// Schiller & Naumann (1935), supplement eqs. 2–4.
    #[default]
    SchillerNaumann,
    /// Stokes drag `3 pi mu D w`, exact for Re_p -> 0; used to check against Maxey–Riley solutions.
    Stokes,
}

/// Particle Reynolds number `Re_p = |w| D / nu` (supplement eq. 4).
/// `slip` [m/s], `diameter` [m], `nu` kinematic viscosity [m^2/s].
pub fn particle_reynolds(slip: f64, diameter: f64, nu: f64) -> f64 {
    slip * diameter / nu
}

/// Schiller–Naumann drag coefficient `C_d = max[0.44, 24/Re_p (1 + 0.15 Re_p^0.687)]`
/// (supplement eq. 3; Schiller & Naumann 1935). Infinite at `Re_p = 0`; use
/// [`schiller_naumann_correction`] where the slip may vanish.
pub fn schiller_naumann_cd(re: f64) -> f64 {
    (24.0 / re * (1.0 + 0.15 * re.powf(0.687))).max(0.44)
}

/// `C_d Re_p / 24`, the factor by which Schiller–Naumann drag exceeds Stokes drag
/// (supplement eq. 3 multiplied by `Re_p/24`). Equal to 1 at `Re_p = 0`, continuous across the
/// switch to the Newton regime `C_d = 0.44` (at `Re_p` about 989).
pub fn schiller_naumann_correction(re: f64) -> f64 {
    (1.0 + 0.15 * re.powf(0.687)).max(0.44 * re / 24.0)
}

impl DragLaw {
    /// Linear drag coefficient `beta` [kg/s] at slip speed `slip` [m/s] for a sphere of
    /// `diameter` [m] in a fluid of density `rho` [kg/m^3] and kinematic viscosity `nu` [m^2/s].
    /// For Schiller–Naumann this is eq. 2 rewritten as `beta = (pi/8) rho C_d D^2 |w|
    /// = 3 pi rho nu D (C_d Re_p / 24)`.
    pub fn beta(self, slip: f64, diameter: f64, rho: f64, nu: f64) -> f64 {
        let stokes = 3.0 * PI * rho * nu * diameter;
        match self {
            DragLaw::Stokes => stokes,
            DragLaw::SchillerNaumann => stokes * schiller_naumann_correction(particle_reynolds(slip, diameter, nu)),
        }
    }

    /// Drag force [N] for slip velocity `w = U_f - u_p` [m/s] (supplement eq. 2 for
    /// Schiller–Naumann).
    pub fn force(self, w: Vec3, diameter: f64, rho: f64, nu: f64) -> Vec3 {
        w * self.beta(w.norm(), diameter, rho, nu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: f64 = 998.2;
    const NU: f64 = 1.0016e-3 / 998.2;

    #[test]
    fn schiller_naumann_linear_form_equals_quadratic_eq2() {
        // Eq. 2 as printed, F = pi/8 rho C_d D^2 |w| w, against beta w, over six decades of Re_p.
        let d = 5e-4;
        for &slip in &[1e-4, 1e-3, 0.0785, 1.0, 10.0, 100.0] {
            let re = particle_reynolds(slip, d, NU);
            let quadratic = PI / 8.0 * RHO * schiller_naumann_cd(re) * d * d * slip * slip;
            let linear = DragLaw::SchillerNaumann.beta(slip, d, RHO, NU) * slip;
            assert!((linear / quadratic - 1.0).abs() < 1e-12, "Re_p {re}: {linear} vs {quadratic}");
        }
    }

    #[test]
    fn schiller_naumann_tends_to_stokes_as_reynolds_vanishes() {
        let d = 5e-4;
        let stokes = DragLaw::Stokes.beta(0.0, d, RHO, NU);
        assert_eq!(DragLaw::SchillerNaumann.beta(0.0, d, RHO, NU), stokes);
        // At Re_p = 1e-8 the correction is 1 + 0.15e-8^0.687 = 1 + 4.7e-7.
        let slip = 1e-8 * NU / d;
        let ratio = DragLaw::SchillerNaumann.beta(slip, d, RHO, NU) / stokes;
        assert!((ratio - 1.0 - 0.15 * 1e-8f64.powf(0.687)).abs() < 1e-15);
    }

    #[test]
    fn drag_coefficient_is_continuous_across_newton_branch() {
        // Find the switch to C_d = 0.44 by bisection; both sides must agree there to 1e-9.
        let (mut lo, mut hi) = (100.0, 5000.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if 24.0 / mid * (1.0 + 0.15 * f64::powf(mid, 0.687)) > 0.44 { lo = mid } else { hi = mid }
        }
        let re_switch = 0.5 * (lo + hi);
        assert!((re_switch - 989.0).abs() < 1.0, "switch at {re_switch}");
        let below = schiller_naumann_cd(re_switch * (1.0 - 1e-10));
        let above = schiller_naumann_cd(re_switch * (1.0 + 1e-10));
        assert!((below - above).abs() < 1e-9 && (above - 0.44).abs() < 1e-9);
        assert_eq!(schiller_naumann_cd(1e4), 0.44);
    }

    #[test]
    fn drag_grows_monotonically_and_continuously_from_re_1e_minus_8_to_1e4() {
        // Physically: more slip, more drag; no jump anywhere, including the C_d = 0.44 switch.
        let d = 5e-4;
        let mut prev = 0.0;
        let n = 12_000;
        for i in 0..=n {
            let re = 10f64.powf(-8.0 + 12.0 * i as f64 / n as f64);
            let slip = re * NU / d;
            let f = DragLaw::SchillerNaumann.beta(slip, d, RHO, NU) * slip;
            assert!(f.is_finite() && f > prev, "Re_p {re}");
            // Neighbouring points differ by 0.23 % in Re_p: the force may not jump by more than 0.5 %.
            if prev > 0.0 {
                assert!(f / prev < 1.005, "jump at Re_p {re}");
            }
            prev = f;
        }
    }

    #[test]
    fn drag_opposes_slip_and_vanishes_with_it() {
        let w = Vec3::new(0.0, 0.0, -0.05);
        let f = DragLaw::SchillerNaumann.force(w, 5e-4, RHO, NU);
        assert!(f.dot(&w) > 0.0 && f.cross(&w).norm() == 0.0);
        assert_eq!(DragLaw::SchillerNaumann.force(Vec3::zeros(), 5e-4, RHO, NU), Vec3::zeros());
    }
}
