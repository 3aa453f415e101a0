//! Restitution of collisions in a liquid. A grain meeting the bed in water must push the liquid
//! film out of the gap first; the slower and lighter the impact, the more of its energy the film
//! takes. The effective restitution falls with the impact Stokes number, the ratio of the
//! pair's inertia to its lubrication resistance, and there is no rebound below St of about 10
//! (Joseph et al. 2001, J. Fluid Mech. 433:329; Gondret, Lance & Petit 2002, Phys. Fluids 14:643).

use std::f64::consts::PI;

/// How the damping slot's restitution is set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestitutionModel {
    /// `contacts.restitution` for every contact (dry scenes).
    #[default]
    Constant,
    /// From each contact's impact Stokes number at first touch ([`legendre_restitution_log`]), with
    /// `contacts.restitution` as the dry value it tends to at large St.
    Stokes,
}

/// Impact Stokes number `St = m* v / (6 pi mu R*^2)`: the pair's effective mass m* [kg] (each
/// grain's mass plus its added mass C_m rho_f V; a fixed grain or a wall counts as infinite),
/// approach speed v [m/s], dynamic viscosity mu [Pa s], effective radius R* [m]. The denominator
/// is the lubrication resistance of the gap, `6 pi mu R*^2 v / h` (Davis, Serayssol & Hinch
/// 1986, J. Fluid Mech. 163:479), so for a sphere on a wall (R* = R) this is Legendre et al.'s
/// `(rho_p + C_m rho_f) v D / (9 mu)`.
pub fn impact_stokes_number(effective_mass: f64, speed: f64, viscosity: f64, effective_radius: f64) -> f64 {
    effective_mass * speed / (6.0 * PI * viscosity * effective_radius * effective_radius)
}

/// Logarithm of the wet restitution of Legendre, Zenit, Daniel & Guiraud (2006, Chem. Eng. Sci.
/// 61:3543), `e = e_dry exp(-35/St)`, their fit to the rebound data of Joseph et al. (2001) and
/// Gondret et al. (2002): `ln e = ln e_dry - 35/St`. The logarithm stays finite until St = 0,
/// where it is minus infinity (no rebound); the damping slot takes it as it is.
pub fn legendre_restitution_log(dry: f64, stokes: f64) -> f64 {
    dry.ln() - 35.0 / stokes.max(0.0)
}

/// Largest dimensionless damping of the table, `c = -sqrt(5) beta`. An explicit step stays
/// stable while the dashpot's rate `c` (in units of the contact's own time scale) times the
/// step is below about one; the DEM step is at most a fifth of the Rayleigh time, about a
/// twentieth of the contact, which leaves room to about c = 10 for one contact. A grain with
/// several such contacts sums their rates: see [`crate::contact::dashpot_scale`].
const MAX_DAMPING: f64 = 8.0;
const TABLE: usize = 161;

/// The restitution that the Hertz law with its damping slot realises when the normal force may
/// not pull (`NormalFloor::Zero`), against the damping ratio beta of supplement eq. 30: with
/// the force clipped at zero the grain leaves before the spring has fully relaxed, so the
/// realised e lies above the e that eq. 30 was written for (anchors section 1: 0.2 -> 0.325).
/// A wet impact must rebound with the e of its Stokes number, so the slot takes the beta that
/// realises it, found in this table.
///
/// In units of the impact speed and the Hertz contact scale, every such contact obeys
/// `s'' = -s^(3/2) - c s^(1/4) s'`, `s(0) = 0`, `s'(0) = 1`, with `c = -sqrt(5) beta` alone:
/// the table integrates it once per `c` (RK4) and reads e as the outward speed when the force
/// first reaches zero.
#[derive(Clone, Debug, PartialEq)]
pub struct RealisedRestitution {
    /// Realised e at `c = k MAX_DAMPING / (TABLE - 1)`, falling with k.
    e: Vec<f64>,
}

impl RealisedRestitution {
    pub fn new() -> Self {
        // Undamped, the contact is elastic exactly (the integration gives 1 to about 1e-11).
        let e = (0..TABLE)
            .map(|k| if k == 0 { 1.0 } else { Self::integrate(k as f64 * MAX_DAMPING / (TABLE - 1) as f64) })
            .collect();
        RealisedRestitution { e }
    }

    /// Realised restitution of dimensionless damping `c`, by RK4 in steps of 1/2000 of the
    /// contact's time scale.
    fn integrate(c: f64) -> f64 {
        let accel = |s: f64, v: f64| {
            let s = s.max(0.0);
            -s * s.sqrt() - c * s.sqrt().sqrt() * v
        };
        let (mut s, mut v, h) = (0.0f64, 1.0f64, 5e-4);
        for _ in 0..200_000 {
            let (k1s, k1v) = (v, accel(s, v));
            let (k2s, k2v) = (v + 0.5 * h * k1v, accel(s + 0.5 * h * k1s, v + 0.5 * h * k1v));
            let (k3s, k3v) = (v + 0.5 * h * k2v, accel(s + 0.5 * h * k2s, v + 0.5 * h * k2v));
            let (k4s, k4v) = (v + h * k3v, accel(s + h * k3s, v + h * k3v));
            s += h / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            // Rebounding, and the spring no longer beats the dashpot: the force is zero from here.
            if v < 0.0 && (s <= 0.0 || s.max(0.0).powf(1.25) + c * v <= 0.0) {
                return -v;
            }
        }
        0.0
    }

    /// Realised restitution of damping ratio `beta` in [-MAX/sqrt 5, 0].
    pub fn realised(&self, beta: f64) -> f64 {
        let x = (-beta * 5f64.sqrt() / MAX_DAMPING * (TABLE - 1) as f64).clamp(0.0, (TABLE - 1) as f64);
        let k = (x as usize).min(TABLE - 2);
        let f = x - k as f64;
        self.e[k] * (1.0 - f) + self.e[k + 1] * f
    }

    /// The damping ratio beta (negative) whose contact realises restitution `e_target`, given
    /// as its logarithm `ln e` (minus infinity: no rebound). Targets below the table's reach
    /// take its strongest damping, which leaves a rebound of [`Self::weakest`].
    pub fn beta_for_log(&self, ln_e: f64) -> f64 {
        let target = ln_e.exp();
        let to_beta = |x: f64| -x * MAX_DAMPING / (TABLE - 1) as f64 / 5f64.sqrt();
        if target >= self.e[0] {
            return 0.0;
        }
        match self.e.iter().position(|&e| e <= target) {
            None => to_beta((TABLE - 1) as f64),
            Some(k) => {
                let (hi, lo) = (self.e[k - 1], self.e[k]);
                to_beta(k as f64 - (target - lo) / (hi - lo))
            }
        }
    }

    /// The smallest restitution the table reaches.
    pub fn weakest(&self) -> f64 {
        self.e[TABLE - 1]
    }
}

impl Default for RealisedRestitution {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Damping;

    #[test]
    fn clipped_contact_table_reproduces_the_anchor_restitutions() {
        // Anchors section 1, measured with the force clipped at zero: 0.2 -> 0.325, 0.5 -> 0.550,
        // 0.8 -> 0.808, 0.95 -> 0.9505; undamped: 1.
        let t = RealisedRestitution::new();
        for (input, realised) in [(0.2, 0.325), (0.5, 0.550), (0.8, 0.808), (0.95, 0.9505)] {
            let e = t.realised(Damping { restitution: input }.beta());
            assert!((e - realised).abs() < 2e-3, "e {input}: {e} vs {realised}");
        }
        assert!((t.realised(0.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn beta_for_a_target_realises_that_target_and_tends_to_full_damping() {
        let t = RealisedRestitution::new();
        for target in [0.9, 0.5, 0.3, 0.1, 0.05] {
            let beta = t.beta_for_log(f64::ln(target));
            assert!((t.realised(beta) - target).abs() < 1e-3 * target.max(0.1), "{target}: {}", t.realised(beta));
        }
        // No rebound wanted (St -> 0): the strongest damping, finite.
        let beta = t.beta_for_log(legendre_restitution_log(0.9, 0.0));
        assert!(beta.is_finite() && (t.realised(beta) - t.weakest()).abs() < 1e-12 && t.weakest() < 0.05);
        assert_eq!(t.beta_for_log(0.0), 0.0);
    }

    #[test]
    fn stokes_number_of_a_wall_impact_is_legendres() {
        // 0.5 mm quartz at 0.1 m/s in water, C_m = 0.5: (rho_p + C_m rho_f) v D / (9 mu).
        let (d, rho_p, rho_f, mu): (f64, f64, f64, f64) = (5e-4, 2650.0, 998.2, 1.0016e-3);
        let m = (rho_p + 0.5 * rho_f) * PI * d.powi(3) / 6.0;
        let st = impact_stokes_number(m, 0.1, mu, 0.5 * d);
        let legendre = (rho_p + 0.5 * rho_f) * 0.1 * d / (9.0 * mu);
        assert!((st / legendre - 1.0).abs() < 1e-12, "{st} vs {legendre}");
        // Anchors section 6: about 15 without the added mass.
        assert!((rho_p * 0.1 * d / (9.0 * mu) - 14.7).abs() < 0.1);
        assert!((legendre_restitution_log(0.9, 35.0) - (0.9f64.ln() - 1.0)).abs() < 1e-15);
        assert_eq!(legendre_restitution_log(0.9, 0.0), f64::NEG_INFINITY);
    }
}
