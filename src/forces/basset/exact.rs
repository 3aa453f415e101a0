//! Exact solutions of the linear Maxey–Riley equation (Stokes drag, added mass and the Basset
//! history with its initial-slip term) in still fluid, for the tests and the trade-off tables.
//!
//! `M du/dt = F - K u - b D^{1/2} u`, with `M = m_p + C_m m_f` [kg], `K = 3 pi mu D` [kg/s],
//! `b = C_B sqrt(pi)` [kg s^-1/2] and `D^{1/2}` the Riemann–Liouville half derivative
//! (`sqrt(pi) D^{1/2} u = int_0^t u'(tau)/sqrt(t - tau) dtau + u(0)/sqrt(t)`, eq. 17 with the
//! initial-slip term). Laplace transform (the half derivative becomes `sqrt(s) U`):
//! `U(s) = (M u_0 + F/s) / (M (sqrt(s) - a_1)(sqrt(s) - a_2))`, `a_1,2` the roots of
//! `x^2 + (b/M) x + K/M`, complex for grains heavier than `1.125/R - 0.5 < 1` (sand in water),
//! both with negative real part. With `L^-1[1/(sqrt(s) - a)] = 1/sqrt(pi t) + a erfcx(-a sqrt t)`
//! (erfcx of complex argument, [`crate::special::erfcx`]), partial fractions give
//! - impulsive start (`F = 0`, `u(0) = u_0`): `u/u_0 = [a_1 E_1 - a_2 E_2] / (a_1 - a_2)`,
//! - start from rest under a constant force: `u/(F/K) = 1 + (K/M) sum_i E_i / (a_i (a_i - a_j))`,
//!
//! with `E_i = erfcx(-a_i sqrt t)` (the `1/sqrt(pi t)` terms cancel). Late times: the impulsive
//! start decays as `u/u_0 -> M b / (2 sqrt(pi) K^2 t^{3/2})`, not exponentially.

use crate::special::erfcx;
use nalgebra::Complex;

/// The linear Maxey–Riley problem of one grain in still fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMaxeyRiley {
    /// Grain plus added mass `M` [kg].
    pub mass: f64,
    /// Stokes drag coefficient `K = 3 pi mu D` [kg/s].
    pub drag: f64,
    /// Basset coefficient `b = C_B sqrt(pi)` [kg s^-1/2].
    pub basset: f64,
}

impl LinearMaxeyRiley {
    /// A sphere of `diameter` [m] and density `rho_p` [kg/m^3] in fluid of density `rho_f`
    /// [kg/m^3] and dynamic viscosity `mu` [Pa s], added-mass coefficient `c_m`.
    pub fn sphere(diameter: f64, rho_p: f64, rho_f: f64, mu: f64, c_m: f64) -> Self {
        let volume = crate::math::sphere_volume(diameter);
        let c_b = super::basset_prefactor(diameter, rho_f, mu / rho_f);
        Self {
            mass: (rho_p + c_m * rho_f) * volume,
            drag: 3.0 * std::f64::consts::PI * mu * diameter,
            basset: c_b * std::f64::consts::PI.sqrt(),
        }
    }

    /// Response time without history, `tau_A = M / K` [s].
    pub fn response_time(&self) -> f64 {
        self.mass / self.drag
    }

    fn roots(&self) -> (Complex<f64>, Complex<f64>) {
        let (beta, gamma) = (self.basset / self.mass, self.drag / self.mass);
        let disc = Complex::new(beta * beta - 4.0 * gamma, 0.0).sqrt();
        ((-beta + disc) / 2.0, (-beta - disc) / 2.0)
    }

    fn scaled(a: Complex<f64>, t: f64) -> Complex<f64> {
        erfcx(-a * t.sqrt())
    }

    /// `u(t) / u(0)` after an impulsive start with slip `u(0)`, no other force; `t` [s] > 0.
    /// (Equal roots, a measure-zero density ratio, are not handled.)
    pub fn impulsive(&self, t: f64) -> f64 {
        let (a1, a2) = self.roots();
        ((a1 * Self::scaled(a1, t) - a2 * Self::scaled(a2, t)) / (a1 - a2)).re
    }

    /// `u(t) / (F/K)` for a grain released from rest under a constant force `F`; `t` [s] >= 0.
    pub fn from_rest(&self, t: f64) -> f64 {
        let (a1, a2) = self.roots();
        let gamma = self.drag / self.mass;
        let sum = Self::scaled(a1, t) / (a1 * (a1 - a2)) + Self::scaled(a2, t) / (a2 * (a2 - a1));
        1.0 + gamma * sum.re
    }

    /// Late-time limit of [`Self::impulsive`]: `M b / (2 sqrt(pi) K^2 t^{3/2})`.
    pub fn impulsive_late(&self, t: f64) -> f64 {
        self.mass * self.basset / (2.0 * std::f64::consts::PI.sqrt() * self.drag * self.drag * t.powf(1.5))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 0.5 mm quartz grain in water of anchors section 2 (R = 2.65, C_m = 0.5).
    fn quartz() -> LinearMaxeyRiley {
        LinearMaxeyRiley::sphere(5e-4, 2650.0, 998.2, 1.0016e-3, 0.5)
    }

    #[test]
    fn start_from_rest_reproduces_the_anchor_table_to_its_four_digits() {
        // Anchors section 2: u/u_t at t/tau_p with Basset, R = 2.65, C_m = 0.5.
        let table = [
            (0.1, 0.0640),
            (0.5, 0.2248),
            (1.0, 0.3460),
            (2.0, 0.4868),
            (5.0, 0.6615),
            (10.0, 0.7618),
            (20.0, 0.8332),
            (50.0, 0.8954),
            (100.0, 0.9262),
            (1000.0, 0.9767),
        ];
        // The table is for R = 2.65 exactly (rho_p = 2645.2, not the 2650 of the cases: at 2650 the
        // curve lies up to 2.4e-4 higher, confirmed by Talbot inversion of U(s)).
        let rho_p = 2.65 * 998.2;
        let p = LinearMaxeyRiley::sphere(5e-4, rho_p, 998.2, 1.0016e-3, 0.5);
        let tau_p = crate::derived::stokes_response_time(5e-4, rho_p, 998.2, 1.0016e-3 / 998.2);
        for (s, want) in table {
            let got = p.from_rest(s * tau_p);
            assert!((got - want).abs() < 6e-5, "t/tau_p {s}: {got:.5} vs {want}");
        }
    }

    #[test]
    fn impulsive_start_begins_at_the_initial_slip_and_decays_as_t_to_the_minus_three_halves() {
        let p = quartz();
        let tau = p.response_time();
        assert!((p.impulsive(1e-12 * tau) - 1.0).abs() < 1e-5);
        // Early: u/u0 = 1 - (2 b / (M sqrt(pi))) sqrt(t) + O(t) from the initial-slip term alone.
        let t = 1e-8 * tau;
        let early = 1.0 - 2.0 * p.basset / (p.mass * std::f64::consts::PI.sqrt()) * t.sqrt();
        assert!((p.impulsive(t) - early).abs() < 2e-7, "{} vs {early}", p.impulsive(t));
        let t = 1e5 * tau;
        let (got, late) = (p.impulsive(t), p.impulsive_late(t));
        assert!((got / late - 1.0).abs() < 1e-3, "{got:e} vs {late:e}");
    }

    #[test]
    fn start_from_rest_at_rho_p_2650_matches_talbot_inversion() {
        // u/u_t by numerical (Talbot) inversion of K / (s (M s + b sqrt(s) + K)) at 30 digits
        // (mpmath `invertlaplace`), an independent route to the same function.
        let p = quartz();
        let tau_p = crate::derived::stokes_response_time(5e-4, 2650.0, 998.2, 1.0016e-3 / 998.2);
        for (s, want) in [(0.5, 0.224_883_667_331_969), (5.0, 0.661_743_55), (100.0, 0.926_300_81)] {
            let got = p.from_rest(s * tau_p);
            assert!((got - want).abs() < 1e-8, "t/tau_p {s}: {got:.10} vs {want}");
        }
    }

    #[test]
    fn without_history_both_solutions_are_exponential() {
        let p = LinearMaxeyRiley { basset: 1e-12 * quartz().basset, ..quartz() };
        let tau = p.response_time();
        for s in [0.1, 1.0, 3.0] {
            assert!((p.impulsive(s * tau) - (-s).exp()).abs() < 1e-6);
            assert!((p.from_rest(s * tau) - (1.0 - (-s).exp())).abs() < 1e-6);
        }
    }
}
