//! The contact law and its slots.

use super::lanes::{Lane, V3};
use crate::math::Vec3;
use std::f64::consts::PI;

/// Whether the normal force may turn attractive at the end of a damped contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalFloor {
    /// `F_n >= 0`: dry grains do not pull each other (default). The measured restitution is then
    /// above the input e (0.2 -> 0.325, 0.5 -> 0.550, 0.8 -> 0.808, 0.95 -> 0.9505).
    #[default]
    Zero,
    /// The damped force is used as it is and may pull at the end of contact; the measured
    /// restitution then equals the input e.
    Attractive,
}

/// Viscoelastic damping slot (supplement eqs. 26–30).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// Coefficient of restitution e in (0, 1].
    pub restitution: f64,
}

impl Damping {
    /// `beta = ln e / sqrt(ln^2 e + pi^2)` (supplement eq. 30), in (-1, 0].
    pub fn beta(&self) -> f64 {
        let l = self.restitution.ln();
        l / (l * l + PI * PI).sqrt()
    }
}

/// Mindlin tangential spring slot with history and Coulomb limit (supplement eqs. 23, 25, 27, 29).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangential {
    /// Coulomb friction coefficient (dimensionless); the supplement uses 0.9.
    pub friction: f64,
}

/// Rolling-resistance slot (constant directional torque, Zhou et al. 1999): `|M_r| = mu_r R* F_n`,
/// opposing the relative spin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rolling {
    /// Rolling friction coefficient (dimensionless).
    pub coefficient: f64,
}

/// A Hertz–Mindlin law: Hertz normal slot (supplement eqs. 22, 24) plus optional slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    pub damping: Option<Damping>,
    pub tangential: Option<Tangential>,
    pub rolling: Option<Rolling>,
    pub floor: NormalFloor,
}

/// Effective properties of one pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProperties {
    /// E* [Pa].
    pub youngs: f64,
    /// G* [Pa].
    pub shear: f64,
    /// R* [m].
    pub radius: f64,
    /// m* [kg].
    pub mass: f64,
}

/// Geometry and kinematics of one contact, seen from body i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState {
    /// Unit normal from i toward j.
    pub normal: Vec3,
    /// Overlap delta_n > 0 [m].
    pub overlap: f64,
    /// Distance from i's centre to the contact point [m] (`R_i - delta/2`).
    pub arm_i: f64,
    /// Distance from j's centre to the contact point [m] (0 for a wall).
    pub arm_j: f64,
    /// Velocity of j's material point at the contact minus i's [m/s].
    pub relative_velocity: Vec3,
    /// Spin of i minus spin of j [rad/s] (rolling slot).
    pub relative_spin: Vec3,
}

/// Force and torques of one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairForce {
    /// Force on i [N]; j receives its opposite.
    pub on_i: Vec3,
    /// Torque on i [N m].
    pub torque_i: Vec3,
    /// Torque on j [N m].
    pub torque_j: Vec3,
    /// Normal force magnitude, positive when repulsive [N].
    pub normal: f64,
    /// Normal and tangential dashpot coefficients `gamma_n`, `gamma_t` the force used [kg/s].
    pub dashpots: (f64, f64),
}

/// [`PairProperties`] of one contact or of a batch (see [`Lane`]), in the same units.
#[derive(Clone, Copy, Debug)]
pub struct PairLanes<T> {
    /// E* [Pa].
    pub youngs: T,
    /// G* [Pa].
    pub shear: T,
    /// R* [m].
    pub radius: T,
    /// m* [kg].
    pub mass: T,
}

/// [`ContactState`] of one contact or of a batch, in the same units.
#[derive(Clone, Copy, Debug)]
pub struct ContactLanes<T> {
    pub normal: V3<T>,
    pub overlap: T,
    pub arm_i: T,
    pub arm_j: T,
    pub relative_velocity: V3<T>,
    pub relative_spin: V3<T>,
}

impl From<ContactState> for ContactLanes<f64> {
    fn from(c: ContactState) -> Self {
        let ContactState { normal, overlap, arm_i, arm_j, relative_velocity, relative_spin } = c;
        let (normal, relative_velocity, relative_spin) =
            (normal.into(), relative_velocity.into(), relative_spin.into());
        ContactLanes { normal, overlap, arm_i, arm_j, relative_velocity, relative_spin }
    }
}

impl From<ContactLanes<f64>> for ContactState {
    fn from(c: ContactLanes<f64>) -> Self {
        let ContactLanes { normal, overlap, arm_i, arm_j, relative_velocity, relative_spin } = c;
        let (normal, relative_velocity, relative_spin) =
            (normal.into(), relative_velocity.into(), relative_spin.into());
        ContactState { normal, overlap, arm_i, arm_j, relative_velocity, relative_spin }
    }
}

/// [`PairForce`] of one contact or of a batch, in the same units.
#[derive(Clone, Copy, Debug)]
pub struct ForceLanes<T> {
    pub on_i: V3<T>,
    pub torque_i: V3<T>,
    pub torque_j: V3<T>,
    pub normal: T,
    pub dashpots: (T, T),
}

/// `2 sqrt(5/6)`, the damping prefactor of eqs. 26–27.
pub(crate) const DAMPING_PREFACTOR: f64 = 1.825_741_858_350_553_7;

/// A slot coefficient out of its range: the case key, the value and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct SlotProblem {
    pub key: &'static str,
    pub value: f64,
    pub allowed: &'static str,
}

impl ContactLaw {
    /// The law of restitution `e`, friction `mu` and rolling friction `mu_r` (dimensionless),
    /// its slots checked together (as LAMMPS `pair granular` checks its sub-models at start-up):
    /// `0 < e <= 1` (damping slot, absent at 1), `mu >= 0` (tangential slot, absent at 0),
    /// `mu_r >= 0`, and a rolling slot only with a tangential one. The first problem is named by
    /// its case key.
    pub fn from_coefficients(
        restitution: f64,
        friction: f64,
        rolling_friction: f64,
        floor: NormalFloor,
    ) -> Result<ContactLaw, SlotProblem> {
        let problem = |key, value, allowed| Err(SlotProblem { key, value, allowed });
        if !(restitution > 0.0 && restitution <= 1.0) {
            return problem("contacts.restitution", restitution, "0 < e <= 1");
        }
        if !(friction.is_finite() && friction >= 0.0) {
            return problem("contacts.friction", friction, "a finite number >= 0");
        }
        if !(rolling_friction.is_finite() && rolling_friction >= 0.0) {
            return problem("contacts.rolling_friction", rolling_friction, "a finite number >= 0");
        }
        if rolling_friction > 0.0 && friction == 0.0 {
            return problem(
                "contacts.rolling_friction",
                rolling_friction,
                "0 unless contacts.friction > 0 (the rolling slot needs the tangential slot)",
            );
        }
        Ok(ContactLaw {
            damping: (restitution < 1.0).then_some(Damping { restitution }),
            tangential: (friction > 0.0).then_some(Tangential { friction }),
            rolling: (rolling_friction > 0.0).then_some(Rolling { coefficient: rolling_friction }),
            floor,
        })
    }

    fn beta(&self) -> f64 {
        self.damping.map_or(0.0, |d| d.beta())
    }

    /// Force of one contact (supplement eqs. 22–30), advancing its tangential spring `spring` [m]
    /// by the step `dt` [s]; see [`PreparedLaw::pair_force`].
    pub fn pair_force(&self, p: &PairProperties, c: &ContactState, spring: &mut Vec3, dt: f64) -> PairForce {
        self.prepare().pair_force(p, c, spring, dt)
    }

    /// The law with its damping ratio worked out once, for loops over many contacts.
    pub fn prepare(&self) -> PreparedLaw {
        PreparedLaw { law: *self, beta: self.beta() }
    }
}

/// A [`ContactLaw`] with beta (supplement eq. 30) computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLaw {
    law: ContactLaw,
    beta: f64,
}

impl PreparedLaw {
    /// Force of one contact (supplement eqs. 22–30), advancing its tangential spring `spring` [m]
    /// by the step `dt` [s]. The spring is first rotated onto the current tangent plane (keeping
    /// its length, as LAMMPS does), then grows by `v_t dt`; at the Coulomb limit it is reset to
    /// the length whose elastic force alone is the limited force.
    #[inline]
    pub fn pair_force(&self, p: &PairProperties, c: &ContactState, spring: &mut Vec3, dt: f64) -> PairForce {
        self.pair_force_damped(p, c, spring, dt, self.beta)
    }

    /// The damping ratio beta of the law's damping slot (supplement eq. 30), 0 without one.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// [`Self::pair_force`] with this contact's own damping ratio `beta` (eq. 30's, in [-1, 0]
    /// or beyond for a film-damped contact in a liquid) instead of the law's.
    #[inline(always)]
    pub fn pair_force_damped(
        &self,
        p: &PairProperties,
        c: &ContactState,
        spring: &mut Vec3,
        dt: f64,
        beta: f64,
    ) -> PairForce {
        let props = PairLanes { youngs: p.youngs, shear: p.shear, radius: p.radius, mass: p.mass };
        let mut lanes = V3::from(*spring);
        let f = self.hertz_mindlin(&props, &(*c).into(), &mut lanes, dt, beta);
        *spring = lanes.into();
        PairForce {
            on_i: f.on_i.into(),
            torque_i: f.torque_i.into(),
            torque_j: f.torque_j.into(),
            normal: f.normal,
            dashpots: f.dashpots,
        }
    }

    /// The Hertz–Mindlin force (supplement eqs. 22–30; Zhu et al. 2007) of one contact, or of
    /// four side by side: the one function that holds the law. Each per-contact branch of the
    /// law is a per-lane choice, so every lane gets the bits it would get alone.
    #[inline(always)]
    pub fn hertz_mindlin<T: Lane>(
        &self,
        p: &PairLanes<T>,
        c: &ContactLanes<T>,
        spring: &mut V3<T>,
        dt: f64,
        beta: T,
    ) -> ForceLanes<T> {
        let zero = T::splat(0.0);
        let n = c.normal;
        let root = (p.radius * c.overlap).sqrt();
        // Normal: Hertz spring (eq. 24) and dashpot (eqs. 26, 28).
        let k_n = T::splat(4.0 / 3.0) * p.youngs * root;
        let gamma_n = T::splat(-DAMPING_PREFACTOR) * beta * (T::splat(2.0) * p.youngs * root * p.mass).sqrt();
        let v_n = c.relative_velocity.dot(&n);
        let mut f_n = k_n * c.overlap - gamma_n * v_n;
        if self.law.floor == NormalFloor::Zero {
            f_n = f_n.max(zero);
        }
        let mut on_i = (-n).scale(f_n);
        let (mut torque_i, mut torque_j) = (V3::zeros(), V3::zeros());
        let mut gamma_tangential = zero;

        if let Some(t) = self.law.tangential {
            let v_t = c.relative_velocity - n.scale(v_n);
            // The spring turned onto the tangent plane keeping its length; squared lengths, so
            // one square root for the rescaling.
            let old_len2 = spring.norm_squared();
            let projected = *spring - n.scale(spring.dot(&n));
            let new_len2 = projected.norm_squared();
            let turned = V3::select(new_len2.gt(zero), projected.scale((old_len2 / new_len2).sqrt()), projected);
            *spring = V3::select(old_len2.gt(zero), turned, *spring);
            *spring += v_t.scale(T::splat(dt));
            // Tangential spring and dashpot (eqs. 23, 25, 27, 29).
            let k_t = T::splat(8.0) * p.shear * root;
            // gamma_t / gamma_n = sqrt(4 G* / E*): a constant of the pair's materials, worked out
            // outside a loop over contacts once this is inlined, where a root per contact was.
            let gamma_t = gamma_n * (T::splat(4.0) * p.shear / p.youngs).sqrt();
            gamma_tangential = gamma_t;
            let mut f_t = spring.scale(k_t) + v_t.scale(gamma_t);
            // No adhesion: a pulling normal force (attractive mode) carries no friction.
            let limit = T::splat(t.friction) * f_n.max(zero);
            let mag2 = f_t.norm_squared();
            let slides = mag2.gt(limit * limit);
            // Most contacts of a bed stick: the root and divisions of the limit only where one
            // of the batch slides (a lane that sticks selects its own force either way).
            if T::any(slides) {
                let ratio = limit / mag2.sqrt();
                // In sliding the spring holds the whole limited force. Storing `f_t - gamma_t
                // v_t` instead (LIGGGHTS, LAMMPS) leaves the spring pointing against the slip
                // when the dashpot dominates, as at first touch; the stiffness then grows with
                // the overlap and the stored spring reverses the friction force on the next
                // step. One division for its three components.
                let held = V3::select(k_t.gt(zero), f_t.scale(ratio / k_t), V3::zeros());
                *spring = V3::select(slides, held, *spring);
                f_t = V3::select(slides, f_t.scale(ratio), f_t);
            }
            on_i += f_t;
            let lever = n.cross(&f_t);
            torque_i += lever.scale(c.arm_i);
            torque_j += lever.scale(c.arm_j);
        }
        if let Some(r) = self.law.rolling {
            let w = c.relative_spin;
            let wn = w.norm_squared().sqrt();
            let m = w.scale(T::splat(-r.coefficient) * p.radius * f_n.max(zero) / wn);
            let spins = wn.gt(zero);
            torque_i = V3::select(spins, torque_i + m, torque_i);
            torque_j = V3::select(spins, torque_j - m, torque_j);
        }
        ForceLanes { on_i, torque_i, torque_j, normal: f_n, dashpots: (gamma_n, gamma_tangential) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props() -> PairProperties {
        PairProperties { youngs: 1e9, shear: 4e8, radius: 1e-3, mass: 1e-5 }
    }

    fn state(overlap: f64, v: Vec3) -> ContactState {
        ContactState {
            normal: Vec3::z(),
            overlap,
            arm_i: 1e-3,
            arm_j: 1e-3,
            relative_velocity: v,
            relative_spin: Vec3::zeros(),
        }
    }

    #[test]
    fn elastic_normal_force_is_hertz() {
        let law = ContactLaw { damping: None, tangential: None, rolling: None, floor: NormalFloor::Zero };
        let f = law.pair_force(&props(), &state(1e-6, Vec3::zeros()), &mut Vec3::zeros(), 1e-6);
        let hertz = 4.0 / 3.0 * 1e9 * (1e-3f64).sqrt() * (1e-6f64).powf(1.5);
        assert!((f.on_i.z + hertz).abs() < 1e-12 * hertz && f.on_i.x == 0.0);
    }

    #[test]
    fn beta_spans_minus_one_to_zero_and_damping_opposes_approach() {
        assert_eq!(Damping { restitution: 1.0 }.beta(), 0.0);
        assert!((Damping { restitution: 1e-12 }.beta() + 1.0).abs() < 0.01);
        let law = ContactLaw {
            damping: Some(Damping { restitution: 0.5 }),
            tangential: None,
            rolling: None,
            floor: NormalFloor::Attractive,
        };
        // j approaching i (moving along -n relative to i): more repulsion than the spring alone.
        let approach = law.pair_force(&props(), &state(1e-6, -Vec3::z()), &mut Vec3::zeros(), 1e-6);
        let separate = law.pair_force(&props(), &state(1e-6, Vec3::z()), &mut Vec3::zeros(), 1e-6);
        assert!(approach.normal > separate.normal);
        // Separating fast at tiny overlap: attractive in that mode, clipped at zero in the other.
        let pull = law.pair_force(&props(), &state(1e-12, Vec3::z() * 10.0), &mut Vec3::zeros(), 1e-6);
        assert!(pull.normal < 0.0);
        let clipped = ContactLaw { floor: NormalFloor::Zero, ..law }.pair_force(
            &props(),
            &state(1e-12, Vec3::z() * 10.0),
            &mut Vec3::zeros(),
            1e-6,
        );
        assert_eq!(clipped.normal, 0.0);
    }

    #[test]
    fn tangential_force_is_capped_by_coulomb_and_spring_reset_to_match() {
        let law = ContactLaw {
            damping: None,
            tangential: Some(Tangential { friction: 0.3 }),
            rolling: None,
            floor: NormalFloor::Zero,
        };
        let mut spring = Vec3::zeros();
        let f = law.pair_force(&props(), &state(1e-6, Vec3::new(100.0, 0.0, 0.0)), &mut spring, 1e-3);
        let ft = Vec3::new(f.on_i.x, f.on_i.y, 0.0).norm();
        assert!((ft - 0.3 * f.normal).abs() < 1e-12 * f.normal, "{ft} vs {}", 0.3 * f.normal);
        // i is dragged along j's relative motion; the spring holds exactly the capped force.
        assert!(f.on_i.x > 0.0);
        let k_t = 8.0 * 4e8 * (1e-3f64 * 1e-6).sqrt();
        assert!((spring.x * k_t - ft).abs() < 1e-12 * ft);
        // The next step, with a stiffer contact, still drags i along: no reversal.
        let g = law.pair_force(&props(), &state(2e-6, Vec3::new(100.0, 0.0, 0.0)), &mut spring, 1e-3);
        assert!(g.on_i.x > 0.0);
        // The friction torque on i turns i so that its contact point follows j.
        assert!(f.torque_i.y > 0.0 && f.torque_i.y == f.torque_j.y);
    }

    #[test]
    fn spring_is_rotated_onto_the_new_tangent_plane_keeping_its_length() {
        let law = ContactLaw {
            damping: None,
            tangential: Some(Tangential { friction: 1e9 }),
            rolling: None,
            floor: NormalFloor::Zero,
        };
        let mut spring = Vec3::new(3e-7, 0.0, 4e-7); // has a normal part
        let mut c = state(1e-6, Vec3::zeros());
        c.normal = Vec3::z();
        law.pair_force(&props(), &c, &mut spring, 1e-6);
        assert!(spring.z.abs() < 1e-20 && (spring.norm() - 5e-7).abs() < 1e-20);
    }

    #[test]
    fn slots_are_checked_together() {
        let f = |e, mu, mu_r| ContactLaw::from_coefficients(e, mu, mu_r, NormalFloor::Zero);
        assert_eq!(f(0.5, 0.0, 0.1).unwrap_err().key, "contacts.rolling_friction");
        assert_eq!(f(0.0, 0.5, 0.0).unwrap_err().key, "contacts.restitution");
        assert_eq!(f(1.5, 0.5, 0.0).unwrap_err().key, "contacts.restitution");
        assert_eq!(f(0.5, -0.1, 0.0).unwrap_err().key, "contacts.friction");
        assert_eq!(f(0.5, 0.5, f64::NAN).unwrap_err().key, "contacts.rolling_friction");
        let law = f(1.0, 0.5, 0.1).unwrap();
        assert!(law.damping.is_none() && law.tangential.is_some() && law.rolling.is_some());
        assert!(f(0.9, 0.0, 0.0).unwrap().tangential.is_none());
    }

    /// Four contacts through the law side by side give each the bits it gets alone, over
    /// contacts that stick and slide, fresh springs and held ones, spinning and not, and every
    /// combination of slots.
    #[test]
    fn four_contacts_side_by_side_give_each_the_bits_it_gets_alone() {
        use crate::contact::lanes::F64x4;
        let mut rng = crate::rng::SplitMix64::new(7);
        let mut v =
            |scale: f64| Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)) * scale;
        // A contact's properties, state, spring and damping ratio.
        type Sample = (PairProperties, ContactState, Vec3, f64);
        let contacts: Vec<Sample> = (0..64)
            .map(|k| {
                let normal = v(1.0).normalize();
                let overlap = 1e-7 * (1.0 + (k % 7) as f64);
                let props =
                    PairProperties { youngs: 1e9, shear: 4e8, radius: 1e-3 * (1.0 + 0.1 * (k % 3) as f64), mass: 1e-5 };
                let state = ContactState {
                    normal,
                    overlap,
                    arm_i: 1e-3 - 0.5 * overlap,
                    arm_j: 1.2e-3 - 0.5 * overlap,
                    // Slow in every other batch, where the held springs stick.
                    relative_velocity: v(if (k / 4) % 2 == 0 { 1e-6 } else { 0.05 }),
                    relative_spin: if k % 5 == 0 { Vec3::zeros() } else { v(30.0) },
                };
                // Fresh springs, small held ones, and ones long past the Coulomb limit (in every
                // other batch of four only, so that some batches have none sliding).
                let spring = match k % 8 {
                    0 | 4 => Vec3::zeros(),
                    7 => v(1e-5),
                    _ => v(1e-9),
                };
                (props, state, spring, -0.3 * (k % 3) as f64)
            })
            .collect();
        let (mut slid, mut stuck) = (0, 0);
        // Batches where no lane slides (the law skips the limit) and where some do.
        let (mut none_slid, mut some_slid) = (0, 0);
        for (floor, friction, rolling) in [
            (NormalFloor::Zero, 0.5, 0.0),
            (NormalFloor::Zero, 0.5, 0.1),
            (NormalFloor::Attractive, 0.3, 0.05),
            (NormalFloor::Zero, 0.0, 0.0),
        ] {
            let law = ContactLaw::from_coefficients(0.6, friction, rolling, floor).unwrap().prepare();
            for four in contacts.chunks(4) {
                let lane = |f: &dyn Fn(&Sample) -> f64| F64x4(std::array::from_fn(|l| f(&four[l])));
                let vector = |f: &dyn Fn(&Sample) -> Vec3| V3::gather(std::array::from_fn(|l| f(&four[l])));
                let props = PairLanes {
                    youngs: lane(&|c| c.0.youngs),
                    shear: lane(&|c| c.0.shear),
                    radius: lane(&|c| c.0.radius),
                    mass: lane(&|c| c.0.mass),
                };
                let state = ContactLanes {
                    normal: vector(&|c| c.1.normal),
                    overlap: lane(&|c| c.1.overlap),
                    arm_i: lane(&|c| c.1.arm_i),
                    arm_j: lane(&|c| c.1.arm_j),
                    relative_velocity: vector(&|c| c.1.relative_velocity),
                    relative_spin: vector(&|c| c.1.relative_spin),
                };
                let mut springs = vector(&|c| c.2);
                let f = law.hertz_mindlin(&props, &state, &mut springs, 1e-6, lane(&|c| c.3));
                let slid_before = slid;
                for (l, c) in four.iter().enumerate() {
                    let mut spring = c.2;
                    let alone = law.pair_force_damped(&c.0, &c.1, &mut spring, 1e-6, c.3);
                    let bits = |v: Vec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
                    assert_eq!(bits(springs.lane(l)), bits(spring), "spring");
                    assert_eq!(bits(f.on_i.lane(l)), bits(alone.on_i), "force");
                    assert_eq!(bits(f.torque_i.lane(l)), bits(alone.torque_i), "torque on i");
                    assert_eq!(bits(f.torque_j.lane(l)), bits(alone.torque_j), "torque on j");
                    assert_eq!(f.normal.0[l].to_bits(), alone.normal.to_bits());
                    assert_eq!(f.dashpots.0.0[l].to_bits(), alone.dashpots.0.to_bits());
                    assert_eq!(f.dashpots.1.0[l].to_bits(), alone.dashpots.1.to_bits());
                    if friction > 0.0 {
                        let elastic = (alone.on_i + c.1.normal * alone.normal).norm();
                        if (elastic - friction * alone.normal.max(0.0)).abs() < 1e-9 * elastic.max(1e-300) {
                            slid += 1;
                        } else {
                            stuck += 1;
                        }
                    }
                }
                if friction > 0.0 {
                    if slid == slid_before { none_slid += 1 } else { some_slid += 1 }
                }
            }
        }
        assert!(slid > 10 && stuck > 10, "both branches taken: {slid} sliding, {stuck} sticking");
        assert!(none_slid > 0 && some_slid > 0, "batches: {none_slid} with none sliding, {some_slid} with some");
    }
}
