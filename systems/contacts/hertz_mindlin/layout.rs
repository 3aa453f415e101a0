//! The grains and sums as the force loop lays them out in memory: one cache line per grain
//! read or written at a contact, and what a step hands to the next.

use super::*;

/// What the force loop reads of a grain at each of its contacts, in one cache line.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
pub(super) struct Motion {
    /// Velocity [m/s].
    pub(super) u: Vec3,
    /// Spin [rad/s].
    pub(super) w: Vec3,
    /// The grain's summed dashpot rate times the step at the last step [-] (zero for a fixed
    /// grain), which scales this step's dashpots.
    pub(super) rate: f64,
}

/// What the force loop needs of a grain that does not change from step to step.
#[derive(Clone, Copy, Default)]
pub(super) struct Body {
    pub(super) r: f64,
    pub(super) m: f64,
    /// Mass with the added mass of the liquid it drags [kg] (the wet Stokes number's, and the
    /// translational inertia its dashpots act on).
    pub(super) m_wet: f64,
    pub(super) fixed: bool,
}

/// A grain's dashpot rate times the step per unit normal and tangential dashpot [1/kg] (see
/// [`rate_per_dashpot`]; zero for a fixed grain, which does not move): apart from [`Body`],
/// since the hand-off of the sums, which reads nothing else of a grain's, streams it for every
/// grain at every step.
#[derive(Clone, Copy, Default)]
pub(super) struct RatePerDashpot(pub(super) f64, pub(super) f64);

impl RatePerDashpot {
    /// Dashpot rate times the step [-] that contacts of summed dashpots `(gamma_n, gamma_t)`
    /// [kg/s] give this grain.
    #[inline]
    pub(super) fn rate_step(&self, dashpots: (f64, f64)) -> f64 {
        dashpots.0 * self.0 + dashpots.1 * self.1
    }
}

/// Dashpot rate times the step per unit normal and tangential dashpot [1/kg], for a grain of
/// translational inertia `m_wet` [kg], mass `m` [kg] and radius `r` [m] at the step `dt` [s].
/// The lever arm is taken as the radius (it is `r - delta/2`): high by at most the overlap's
/// fraction of the radius, which errs on the stable side.
pub(super) fn rate_per_dashpot(m_wet: f64, m: f64, r: f64, dt: f64) -> RatePerDashpot {
    let moment = 0.4 * m * r * r;
    RatePerDashpot(dt * dashpot_rate(1.0, 0.0, m_wet, moment, r), dt * dashpot_rate(0.0, 1.0, m_wet, moment, r))
}

/// Each grain's summed dashpot rate times the step at the last step [-] (see
/// [`saltus_kernels::contact::dashpot_scale`]), by grain id: the one thing of the contact law's that a
/// step hands to the next besides the springs, so snapshots hold it.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct DashpotRates(pub Vec<f64>);

/// Set where grains were spawned into a running world (an MPI rank taking in the grains that
/// come into its reach): the contact law copies their constants (radius, masses, dashpot
/// rates), which it otherwise copies once, at its first step.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct NewGrains(pub bool);

/// What the system keeps between steps (buffers, rebuilt as needed).
#[derive(Default)]
pub struct Scratch {
    /// Centre [m] and radius [m] of each grain, packed for the test of whether a pair touches.
    pub(super) centres: Vec<[f64; 4]>,
    pub(super) motion: Vec<Motion>,
    pub(super) bodies: Vec<Body>,
    pub(super) rates: Vec<RatePerDashpot>,
    /// The step [s] the moving grains' dashpot rates per dashpot were worked out for.
    pub(super) dt: f64,
    /// One set of sums per lane (see the system).
    pub(super) sums: Vec<Sums>,
    /// Where each grain's sums go, by grain id: its own entry, or for a fixed grain (whose sums
    /// no grain reads) one shared entry past the last grain's, so that a step zeroes one entry
    /// for the bed rather than one per bed grain (a seventh of a hex-bed step).
    pub(super) sink: Vec<u32>,
}

/// One grain's sums over its contacts, in one cache line.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
pub(super) struct Accumulated {
    /// [N].
    pub(super) force: Vec3,
    /// [N m].
    pub(super) torque: Vec3,
    /// Summed unscaled normal and tangential dashpots [kg/s], which give the grain's dashpot
    /// rate (linear in them, so summed per grain rather than per contact).
    pub(super) dashpots: (f64, f64),
}

/// What the copy of the moving grains' state reads and writes, by row: centres, velocities and
/// spins of one bevy table, and the grains' motion, packed centres and last dashpot rates.
pub(super) type MotionRows<'a> =
    (&'a [Position], &'a [Velocity], &'a [Spin], &'a mut [Motion], &'a mut [[f64; 4]], &'a [f64]);

/// What the hand-off of the sums reads and writes, by row: each lane's sums, the grains' rates
/// per dashpot, their force and torque accumulators and their dashpot rates for the next step.
pub(super) type HandRows<'a> =
    (Vec<&'a mut [Accumulated]>, &'a [RatePerDashpot], &'a mut [Force], &'a mut [Torque], &'a mut [f64]);

impl Accumulated {
    /// A grain's sums over every lane (one entry of each), added in lane order, each lane's left
    /// at zero for the next walk: the sums are in cache here, so this costs no pass of its own.
    #[inline]
    pub(super) fn take_summed<'a>(lanes: impl IntoIterator<Item = &'a mut Accumulated>) -> Accumulated {
        let mut lanes = lanes.into_iter().map(std::mem::take);
        let mut a = lanes.next().expect("two lanes at least");
        for b in lanes {
            a.force += b.force;
            a.torque += b.torque;
            a.dashpots.0 += b.dashpots.0;
            a.dashpots.1 += b.dashpots.1;
        }
        a
    }

    /// Hands these sums to a grain: its force [N] and torque [N m] accumulators, and its dashpot
    /// rate for the next step from its `rates` per dashpot.
    #[inline]
    pub(super) fn hand_to(&self, rates: &RatePerDashpot, force: &mut Force, torque: &mut Torque, rate: &mut f64) {
        (force.0, torque.0) = (self.force, self.torque);
        *rate = rates.rate_step(self.dashpots);
    }
}

/// Effective mass [kg] of a grain of mass `a` [kg] (and whether it is fixed) against a partner
/// `b` (`None`: a wall). Fixed grains move with no mass of their own: against one the pair's mass
/// is the moving grain's; zero for two fixed grains.
pub(super) fn pair_mass(a: (f64, bool), b: Option<(f64, bool)>) -> f64 {
    match b.map(|b| (a.1, b.1, b.0)) {
        None | Some((false, true, _)) => a.0,
        Some((false, false, b)) => harmonic(a.0, Some(b)),
        Some((true, false, b)) => b,
        Some((true, true, _)) => 0.0,
    }
}

/// Effective radius R* [m] and mass m* [kg] of grains `a` and `b`, for [`Candidate::pair`].
pub(super) fn pair_constants(a: &Body, b: &Body) -> [f64; 2] {
    [harmonic(a.r, Some(b.r)), pair_mass((a.m, a.fixed), Some((b.m, b.fixed)))]
}

/// The effective mass [kg] of grain `i` and partner `j` (`None`: a wall), added mass included:
/// the wet Stokes number's.
pub(super) fn wet_pair_mass(bodies: &[Body], i: u32, j: Option<u32>) -> f64 {
    let a = &bodies[i as usize];
    pair_mass((a.m_wet, a.fixed), j.map(|j| (bodies[j as usize].m_wet, bodies[j as usize].fixed)))
}
