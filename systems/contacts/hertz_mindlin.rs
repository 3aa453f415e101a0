//! Hertz–Mindlin forces of the candidate pairs the case's detector found, with each pair's
//! tangential spring kept beside it.

use super::candidates::Candidates;
use super::pair_list::{Candidate, PairKey};
use super::periodic::Periodic;
use super::surfaces::{SurfaceModel, SurfaceScene};
use crate::contact::geometry::sphere_sphere_lanes;
use crate::contact::lanes::{F64x4, Lane, V3};
use crate::contact::{
    ContactLaw, ContactState, ElasticMaterial, PairForce, PairLanes, PairProperties, PreparedLaw, RealisedRestitution,
    dashpot_rate, dashpot_scale, dashpot_scale_lanes, deep_overlap_cause, effective_shear, effective_youngs, geometry,
    harmonic, impact_stokes_number, legendre_restitution_log,
};
use crate::math::Vec3;
use crate::surface::SurfaceContact;
use crate::systems::components::{AddedMass, Fixed, Force, ParticleId, Position, Sphere, Spin, Torque, Velocity};
use crate::systems::resources::{Clock, Fault, FaultKind};
use crate::systems::rows::{TABLES, id_range, threads_for};
use crate::systems::stage_times::{StageTimes, start, stop};
use crate::systems::workers::StepThreads;
use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;

/// A plane wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallModel {
    /// A point of the plane [m].
    pub point: Vec3,
    /// Unit normal into the domain.
    pub normal: Vec3,
    /// Effective moduli (E*, G*) [Pa] of a grain against this wall.
    pub moduli: (f64, f64),
}

/// The contact law of the scene and what it acts between.
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct ContactModel {
    pub law: ContactLaw,
    /// Effective moduli (E*, G*) [Pa] of two grains.
    pub moduli: (f64, f64),
    pub walls: Vec<WallModel>,
    /// A run stops when an overlap exceeds this fraction of the smaller radius.
    pub max_overlap_ratio: f64,
    /// Threads computing the contact forces (1: this one only).
    pub threads: usize,
    /// The wet restitution model, when the case asks for it.
    pub wet: Option<WetDamping>,
}

/// Damping of contacts in a liquid (`contacts.restitution_model = "stokes"`): each contact's
/// restitution is set at its first touch from its impact Stokes number (Legendre et al. 2006),
/// and its damping ratio is the one that realises that restitution under the clipped normal
/// force.
#[derive(Clone, Debug, PartialEq)]
pub struct WetDamping {
    /// Restitution at large Stokes number (`contacts.restitution`).
    pub dry: f64,
    /// Dynamic viscosity of the liquid [Pa s].
    pub viscosity: f64,
    pub table: RealisedRestitution,
}

impl WetDamping {
    /// Damping ratio of a contact of effective mass `mass` [kg] (added mass included) and
    /// radius `radius` [m] that began at approach speed `speed` [m/s].
    pub fn beta(&self, mass: f64, speed: f64, radius: f64) -> f64 {
        let st = impact_stokes_number(mass, speed, self.viscosity, radius);
        self.table.beta_for_log(legendre_restitution_log(self.dry, st))
    }
}

/// Below this many candidate pairs per thread, handing a share to a worker costs more than it
/// saves (a hand-off about a microsecond; a candidate a few nanoseconds, a touching pair tens).
pub const MIN_PAIRS_PER_THREAD: usize = 1024;

/// Candidates per block when the list is dealt to several threads, block by block in turn. The
/// list is sorted by grain, and how many pairs of a stretch of it touch (the costly ones)
/// depends on where its grains are: in a collapse the bottom layers touch while the top ones
/// still fall free, so halves of the list would leave one thread most of the work.
const BLOCK: usize = 512;

/// Lanes the candidate list is summed in, at the least (see the system).
const MIN_LANES: usize = 2;

/// Effective moduli (E*, G*) [Pa] of a grain of material `a` against `b` (`None`: rigid),
/// computed once when the scene is built rather than per contact.
pub fn moduli(a: &ElasticMaterial, b: Option<&ElasticMaterial>) -> (f64, f64) {
    (effective_youngs(a, b), effective_shear(a, b))
}

/// One contact in one step, for tests and diagnostics (recorded only when the resource exists).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRecord {
    pub step: u64,
    pub i: u32,
    /// The partner grain, or `None` for a wall.
    pub j: Option<u32>,
    /// Overlap [m].
    pub overlap: f64,
    /// Normal force, positive repulsive [N].
    pub normal_force: f64,
    /// Force on i [N].
    pub force_on_i: Vec3,
}

#[derive(Resource, Default, Debug)]
pub struct ContactLog(pub Vec<ContactRecord>);

/// What each grain touched this step, kept only when a case takes saltation statistics or
/// records diagnostics: the centre height [m] of the lowest partner by grain id, minus infinity
/// for a wall or a fixed grain, plus infinity for none. Hop detection tells bed contacts from
/// mid-air collisions by it.
#[derive(Resource, Default, Debug, Clone, PartialEq)]
pub struct ContactTally {
    pub lowest_partner: Vec<f64>,
    /// Touching contacts this step.
    pub touching: u64,
    /// The deepest overlap this step over the smaller radius of its pair [-].
    pub deepest: f64,
}

/// What the force loop reads of a grain at each of its contacts, in one cache line.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
struct Motion {
    /// Velocity [m/s].
    u: Vec3,
    /// Spin [rad/s].
    w: Vec3,
    /// The grain's summed dashpot rate times the step at the last step [-] (zero for a fixed
    /// grain), which scales this step's dashpots.
    rate: f64,
}

/// What the force loop needs of a grain that does not change from step to step.
#[derive(Clone, Copy, Default)]
struct Body {
    r: f64,
    m: f64,
    /// Mass with the added mass of the liquid it drags [kg] (the wet Stokes number's, and the
    /// translational inertia its dashpots act on).
    m_wet: f64,
    fixed: bool,
}

/// A grain's dashpot rate times the step per unit normal and tangential dashpot [1/kg] (see
/// [`rate_per_dashpot`]; zero for a fixed grain, which does not move): apart from [`Body`],
/// since the hand-off of the sums, which reads nothing else of a grain's, streams it for every
/// grain at every step.
#[derive(Clone, Copy, Default)]
struct RatePerDashpot(f64, f64);

impl RatePerDashpot {
    /// Dashpot rate times the step [-] that contacts of summed dashpots `(gamma_n, gamma_t)`
    /// [kg/s] give this grain.
    #[inline]
    fn rate_step(&self, dashpots: (f64, f64)) -> f64 {
        dashpots.0 * self.0 + dashpots.1 * self.1
    }
}

/// Dashpot rate times the step per unit normal and tangential dashpot [1/kg], for a grain of
/// translational inertia `m_wet` [kg], mass `m` [kg] and radius `r` [m] at the step `dt` [s].
/// The lever arm is taken as the radius (it is `r - delta/2`): high by at most the overlap's
/// fraction of the radius, which errs on the stable side.
fn rate_per_dashpot(m_wet: f64, m: f64, r: f64, dt: f64) -> RatePerDashpot {
    let moment = 0.4 * m * r * r;
    RatePerDashpot(dt * dashpot_rate(1.0, 0.0, m_wet, moment, r), dt * dashpot_rate(0.0, 1.0, m_wet, moment, r))
}

/// Each grain's summed dashpot rate times the step at the last step [-] (see
/// [`crate::contact::dashpot_scale`]), by grain id: the one thing of the contact law's that a
/// step hands to the next besides the springs, so snapshots hold it.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct DashpotRates(pub Vec<f64>);

/// What the system keeps between steps (buffers, rebuilt as needed).
#[derive(Default)]
pub struct Scratch {
    /// Centre [m] and radius [m] of each grain, packed for the test of whether a pair touches.
    centres: Vec<[f64; 4]>,
    motion: Vec<Motion>,
    bodies: Vec<Body>,
    rates: Vec<RatePerDashpot>,
    /// The step [s] the moving grains' dashpot rates per dashpot were worked out for.
    dt: f64,
    /// One set of sums per lane (see the system).
    sums: Vec<Sums>,
    /// Where each grain's sums go, by grain id: its own entry, or for a fixed grain (whose sums
    /// no grain reads) one shared entry past the last grain's, so that a step zeroes one entry
    /// for the bed rather than one per bed grain (a seventh of a hex-bed step).
    sink: Vec<u32>,
}

/// One grain's sums over its contacts, in one cache line.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
struct Accumulated {
    /// [N].
    force: Vec3,
    /// [N m].
    torque: Vec3,
    /// Summed unscaled normal and tangential dashpots [kg/s], which give the grain's dashpot
    /// rate (linear in them, so summed per grain rather than per contact).
    dashpots: (f64, f64),
}

/// What the copy of the moving grains' state reads and writes, by row: centres, velocities and
/// spins of one bevy table, and the grains' motion, packed centres and last dashpot rates.
type MotionRows<'a> = (&'a [Position], &'a [Velocity], &'a [Spin], &'a mut [Motion], &'a mut [[f64; 4]], &'a [f64]);

/// What the hand-off of the sums reads and writes, by row: each lane's sums, the grains' rates
/// per dashpot, their force and torque accumulators and their dashpot rates for the next step.
type HandRows<'a> =
    (Vec<&'a mut [Accumulated]>, &'a [RatePerDashpot], &'a mut [Force], &'a mut [Torque], &'a mut [f64]);

/// Force and torque sums of one walk through (part of) the candidate list.
#[derive(Default)]
struct Sums {
    /// By grain.
    acc: Vec<Accumulated>,
    /// A block's candidates the walk's second pass takes: slots, [`TOUCHES`] set for grain
    /// pairs that touch.
    near: Vec<u32>,
    /// The walk's contacts, when a [`ContactLog`] is kept.
    log: Vec<ContactRecord>,
    /// The first contact deeper than the model allows.
    too_deep: Option<Contact>,
    /// Lowest partner by grain, when a [`ContactTally`] is kept.
    lowest: Vec<f64>,
    /// Touching contacts, and the deepest overlap over the smaller radius [-], when a
    /// [`ContactTally`] is kept.
    touching: u64,
    deepest: f64,
}

impl Accumulated {
    /// A grain's sums over every lane (one entry of each), added in lane order, each lane's left
    /// at zero for the next walk: the sums are in cache here, so this costs no pass of its own.
    #[inline]
    fn take_summed<'a>(lanes: impl IntoIterator<Item = &'a mut Accumulated>) -> Accumulated {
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
    fn hand_to(&self, rates: &RatePerDashpot, force: &mut Force, torque: &mut Torque, rate: &mut f64) {
        (force.0, torque.0) = (self.force, self.torque);
        *rate = rates.rate_step(self.dashpots);
    }
}

impl Sums {
    /// Walks the candidates of `blocks`, adding each contact's force and torques into the sums,
    /// which are zero: the last step's hand-off took them (see [`Accumulated::take_summed`]).
    fn walk(&mut self, blocks: &mut [&mut [Candidate]], grains: Grains, set: &Setting, step: u64) {
        let n = grains.bodies.len() + 1;
        if self.acc.len() != n {
            self.acc.clear();
            self.acc.resize(n, Accumulated::default());
        }
        self.log.clear();
        self.too_deep = None;
        self.lowest.clear();
        self.touching = 0;
        self.deepest = 0.0;
        if set.tally {
            self.lowest.resize(grains.bodies.len(), f64::INFINITY);
        }
        // First, with no branch on it (which way it goes is a coin toss in a bed), which grain
        // pairs touch, and which of the rest still hold a history to forget; then those go in
        // list order, the touching ones to the law four at a time (see
        // `crate::contact::lanes`). A batch is flushed before a wall's contact, so every
        // contact's sums are added in list order.
        let mut batch = Batch::default();
        let mut near = std::mem::take(&mut self.near);
        for block in blocks.iter_mut() {
            let block: &mut [Candidate] = block;
            near.resize(block.len(), 0);
            let mut n = 0;
            for (k, pair) in block.iter().enumerate() {
                let (mark, keep) = match pair.key {
                    PairKey::Grains(i, j) => {
                        let touches = close(i, j, grains, set);
                        ((touches as u32) << 31, touches | pair.held)
                    }
                    PairKey::Wall { .. } => (0, true),
                };
                near[n] = k as u32 | mark;
                n += keep as usize;
            }
            for &entry in &near[..n] {
                let (k, touches) = (entry & !TOUCHES, entry & TOUCHES != 0);
                let pair = &mut block[k as usize];
                if let PairKey::Grains(i, j) = pair.key {
                    if !touches {
                        pair.part();
                        continue;
                    }
                    pair.held = true;
                    if let Some(p) = touching(pair, k, i, j, grains, set) {
                        batch.pending[batch.len] = p;
                        batch.len += 1;
                        if batch.len == LANES {
                            self.flush(&mut batch, block, grains, set, step);
                        }
                    }
                    continue;
                }
                self.flush(&mut batch, block, grains, set, step);
                let pair = &mut block[k as usize];
                let Some(r) = wall_ready(pair, grains, set) else { continue };
                let f = set.law.pair_force_damped(&r.props, &r.state, &mut pair.spring, set.dt, r.beta);
                self.take(&r.contact(f), grains, set, step);
            }
            self.flush(&mut batch, block, grains, set, step);
        }
        self.near = near;
    }

    /// The forces of the batch's grain pairs, four side by side (a short batch padded with
    /// copies of its first pair, whose results are dropped), added into the sums in order; the
    /// batch is left empty.
    // One copy of the batch's code, not one per place that flushes: the loop then fits the
    // processor's cache of decoded instructions.
    #[inline(never)]
    fn flush(&mut self, batch: &mut Batch, block: &mut [Candidate], g: Grains, set: &Setting, step: u64) {
        let n = batch.len;
        if n == 0 {
            return;
        }
        for l in n..LANES {
            batch.pending[l] = batch.pending[0];
        }
        let p = &batch.pending;
        let (ci, cj) = (|p: &Pending| &g.centres[p.i as usize], |p: &Pending| &g.centres[p.j as usize]);
        let (ri, rj) = (lanes(p, |p| ci(p)[3]), lanes(p, |p| cj(p)[3]));
        let d = V3::new(
            lanes(p, |p| cj(p)[0] - ci(p)[0]),
            lanes(p, |p| cj(p)[1] - ci(p)[1]),
            lanes(p, |p| cj(p)[2] - ci(p)[2]),
        );
        let d = set.periodic.nearest_lanes(d);
        let (mi, mj) = (|p: &Pending| &g.motion[p.i as usize], |p: &Pending| &g.motion[p.j as usize]);
        let state = sphere_sphere_lanes(
            d,
            d.norm_squared().sqrt(),
            ri,
            vectors(p, |p| mi(p).u),
            vectors(p, |p| mi(p).w),
            rj,
            vectors(p, |p| mj(p).u),
            vectors(p, |p| mj(p).w),
        );
        let (youngs, shear) = set.model.moduli;
        let props = PairLanes {
            youngs: F64x4::splat(youngs),
            shear: F64x4::splat(shear),
            radius: lanes(p, |p| block[p.slot as usize].pair[0]),
            mass: lanes(p, |p| block[p.slot as usize].pair[1]),
        };
        let beta = match set.model.wet {
            None => F64x4::splat(set.law.beta()),
            Some(_) => lanes(p, |p| block[p.slot as usize].damping),
        };
        // Dashpots are linear in beta: scaling beta scales both (see `crate::contact::stable_damping`).
        let scale = dashpot_scale_lanes(lanes(p, |p| mi(p).rate), lanes(p, |p| mj(p).rate));
        let mut springs = vectors(p, |p| block[p.slot as usize].spring);
        let f = set.law.hertz_mindlin(&props, &state, &mut springs, set.dt, beta * scale);
        for (l, p) in p.iter().enumerate().take(n) {
            block[p.slot as usize].spring = springs.lane(l);
            let force = PairForce {
                on_i: f.on_i.lane(l),
                torque_i: f.torque_i.lane(l),
                torque_j: f.torque_j.lane(l),
                normal: f.normal.0[l],
                dashpots: (f.dashpots.0.0[l], f.dashpots.1.0[l]),
            };
            let contact = Contact {
                i: p.i,
                j: Some(p.j),
                overlap: state.overlap.0[l],
                r_min: ri.0[l].min(rj.0[l]),
                force,
                dashpots: unscaled(force.dashpots, scale.0[l]),
            };
            self.take(&contact, g, set, step);
        }
        batch.len = 0;
    }

    /// Adds contact `c`'s force, torques and rates into the sums, and notes what the step keeps
    /// of it.
    #[inline(always)]
    fn take(&mut self, c: &Contact, grains: Grains, set: &Setting, step: u64) {
        if self.too_deep.is_none() && c.overlap > set.model.max_overlap_ratio * c.r_min {
            self.too_deep = Some(*c);
        }
        let f = c.force;
        let a = &mut self.acc[grains.sink[c.i as usize] as usize];
        a.force += f.on_i;
        a.torque += f.torque_i;
        a.dashpots.0 += c.dashpots.0;
        a.dashpots.1 += c.dashpots.1;
        if let Some(j) = c.j {
            let b = &mut self.acc[grains.sink[j as usize] as usize];
            b.force -= f.on_i;
            b.torque += f.torque_j;
            b.dashpots.0 += c.dashpots.0;
            b.dashpots.1 += c.dashpots.1;
        }
        if set.tally {
            self.touching += 1;
            self.deepest = self.deepest.max(c.overlap / c.r_min);
            let low = |k: Option<u32>| match k {
                Some(k) if !grains.bodies[k as usize].fixed => grains.centres[k as usize][2],
                _ => f64::NEG_INFINITY,
            };
            let i = c.i as usize;
            self.lowest[i] = self.lowest[i].min(low(c.j));
            if let Some(j) = c.j {
                self.lowest[j as usize] = self.lowest[j as usize].min(low(Some(c.i)));
            }
        }
        if set.logging {
            self.log.push(ContactRecord {
                step,
                i: c.i,
                j: c.j,
                overlap: c.overlap,
                normal_force: f.normal,
                force_on_i: f.on_i,
            });
        }
    }
}

/// What one touching pair gives this step.
#[derive(Clone, Copy, Debug)]
struct Contact {
    i: u32,
    /// The partner grain, or `None` for a wall.
    j: Option<u32>,
    /// Overlap [m].
    overlap: f64,
    /// The smaller radius of the two [m].
    r_min: f64,
    force: PairForce,
    /// The contact's unscaled normal and tangential dashpots [kg/s].
    dashpots: (f64, f64),
}

/// The grains as the force loop reads them, by grain id.
#[derive(Clone, Copy)]
struct Grains<'a> {
    centres: &'a [[f64; 4]],
    motion: &'a [Motion],
    bodies: &'a [Body],
    /// Where each grain's sums go (see [`Scratch::sink`]).
    sink: &'a [u32],
}

/// What every pair's force needs to know of the step.
struct Setting<'a> {
    model: &'a ContactModel,
    law: PreparedLaw,
    periodic: Periodic,
    dt: f64,
    /// Whether each contact is recorded.
    logging: bool,
    /// Whether each grain's lowest partner is kept.
    tally: bool,
}

/// A grain touching a wall, with all the law needs of it but its spring.
#[derive(Clone, Copy)]
struct Ready {
    /// The grain.
    i: u32,
    /// Its radius [m].
    r: f64,
    props: PairProperties,
    state: ContactState,
    /// The contact's damping ratio, its dashpot scale applied [-].
    beta: f64,
    /// The dashpot scale (see `crate::contact::stable_damping`) [-].
    scale: f64,
}

impl Ready {
    /// What the pair gives this step with the law's `force`.
    #[inline(always)]
    fn contact(&self, force: PairForce) -> Contact {
        Contact {
            i: self.i,
            j: None,
            overlap: self.state.overlap,
            r_min: self.r,
            force,
            dashpots: unscaled(force.dashpots, self.scale),
        }
    }
}

/// Wall candidate `pair` ready for the law (supplement eqs. 22–30), or `None` (its spring
/// zeroed: a contact that opened forgets it) when the grain is off the wall.
#[inline(always)]
fn wall_ready(pair: &mut Candidate, g: Grains, set: &Setting) -> Option<Ready> {
    let model = set.model;
    let PairKey::Wall { grain, wall } = pair.key else { unreachable!("grain pairs go by `touching`") };
    let wm = &model.walls[wall as usize];
    let c = &g.centres[grain as usize];
    let overlap = c[3] - (Vec3::new(c[0], c[1], c[2]) - wm.point).dot(&wm.normal);
    if overlap <= 0.0 {
        pair.part();
        return None;
    }
    let (b, mo) = (&g.bodies[grain as usize], &g.motion[grain as usize]);
    let props = PairProperties { youngs: wm.moduli.0, shear: wm.moduli.1, radius: b.r, mass: b.m };
    let state = geometry::sphere_wall(overlap, wm.normal, b.r, mo.u, mo.w);
    let beta = match &model.wet {
        None => set.law.beta(),
        Some(wet) => {
            if pair.damping.is_nan() {
                let approach = (-state.relative_velocity.dot(&state.normal)).max(0.0);
                pair.damping = wet.beta(wet_pair_mass(g.bodies, grain, None), approach, props.radius);
            }
            pair.damping
        }
    };
    // Dashpots are linear in beta: scaling beta scales both (see `crate::contact::stable_damping`).
    let scale = dashpot_scale(mo.rate, 0.0);
    Some(Ready { i: grain, r: b.r, props, state, beta: beta * scale, scale })
}

/// Whether grains `i` and `j` overlap (their nearest periodic images).
#[inline(always)]
fn close(i: u32, j: u32, g: Grains, set: &Setting) -> bool {
    let (ci, cj) = (&g.centres[i as usize], &g.centres[j as usize]);
    let d = set.periodic.nearest(Vec3::new(cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]));
    let reach = ci[3] + cj[3];
    d.norm_squared() < reach * reach
}

/// The bit of a [`Sums::near`] entry that says its grain pair touches (blocks are far shorter
/// than 2^31 candidates).
const TOUCHES: u32 = 1 << 31;

/// Contacts the law computes side by side.
const LANES: usize = 4;

/// A touching grain pair waiting for the law: its slot in its block and its grains.
#[derive(Clone, Copy, Default)]
struct Pending {
    slot: u32,
    i: u32,
    j: u32,
}

/// Grain pairs waiting for the law, at most [`LANES`].
#[derive(Default)]
struct Batch {
    pending: [Pending; LANES],
    len: usize,
}

/// One quantity of each pending pair, side by side.
#[inline(always)]
fn lanes(p: &[Pending; LANES], f: impl Fn(&Pending) -> f64) -> F64x4 {
    F64x4(std::array::from_fn(|l| f(&p[l])))
}

/// One vector of each pending pair, side by side.
#[inline(always)]
fn vectors(p: &[Pending; LANES], f: impl Fn(&Pending) -> Vec3) -> V3<F64x4> {
    V3::gather(std::array::from_fn(|l| f(&p[l])))
}

/// Touching grain pair `pair` (grains `i < j`, at `slot` of its block) as the law will take it,
/// or `None` when both are fixed.
#[inline(always)]
fn touching(pair: &mut Candidate, slot: u32, i: u32, j: u32, g: Grains, set: &Setting) -> Option<Pending> {
    if pair.pair[0].is_nan() {
        pair.pair = pair_constants(&g.bodies[i as usize], &g.bodies[j as usize]);
    }
    // Two fixed grains: neither moves, nothing to compute.
    if pair.pair[1] == 0.0 {
        return None;
    }
    if let Some(wet) = &set.model.wet
        && pair.damping.is_nan()
    {
        // Once per contact: the approach speed the wet restitution is set by.
        let (ci, cj) = (&g.centres[i as usize], &g.centres[j as usize]);
        let d = set.periodic.nearest(Vec3::new(cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]));
        let dist2 = d.norm_squared();
        let (mi, mj) = (&g.motion[i as usize], &g.motion[j as usize]);
        let state = geometry::sphere_sphere(d, dist2.sqrt(), ci[3], mi.u, mi.w, cj[3], mj.u, mj.w);
        let approach = (-state.relative_velocity.dot(&state.normal)).max(0.0);
        pair.damping = wet.beta(wet_pair_mass(g.bodies, i, Some(j)), approach, pair.pair[0]);
    }
    Some(Pending { slot, i, j })
}

/// Dashpots `(gamma_n, gamma_t)` [kg/s] a contact used at dashpot scale `scale`, before it.
#[inline(always)]
fn unscaled(dashpots: (f64, f64), scale: f64) -> (f64, f64) {
    let unscale = if scale < 1.0 { 1.0 / scale } else { 1.0 };
    (dashpots.0 * unscale, dashpots.1 * unscale)
}

/// Effective mass [kg] of a grain of mass `a` [kg] (and whether it is fixed) against a partner
/// `b` (`None`: a wall). Fixed grains move with no mass of their own: against one the pair's mass
/// is the moving grain's; zero for two fixed grains.
fn pair_mass(a: (f64, bool), b: Option<(f64, bool)>) -> f64 {
    match b.map(|b| (a.1, b.1, b.0)) {
        None | Some((false, true, _)) => a.0,
        Some((false, false, b)) => harmonic(a.0, Some(b)),
        Some((true, false, b)) => b,
        Some((true, true, _)) => 0.0,
    }
}

/// Effective radius R* [m] and mass m* [kg] of grains `a` and `b`, for [`Candidate::pair`].
fn pair_constants(a: &Body, b: &Body) -> [f64; 2] {
    [harmonic(a.r, Some(b.r)), pair_mass((a.m, a.fixed), Some((b.m, b.fixed)))]
}

/// The effective mass [kg] of grain `i` and partner `j` (`None`: a wall), added mass included:
/// the wet Stokes number's.
fn wet_pair_mass(bodies: &[Body], i: u32, j: Option<u32>) -> f64 {
    let a = &bodies[i as usize];
    pair_mass((a.m_wet, a.fixed), j.map(|j| (bodies[j as usize].m_wet, bodies[j as usize].fixed)))
}

/// The Hertz–Mindlin force of a grain's contact with a surface (supplement eqs. 22–30), its
/// spring advanced in place: a wall contact with the surface's local normal, and Hertz's
/// effective radius from the surface's curvature (a ball's; flat for every other shape).
#[inline]
fn surface_contact(sc: &mut SurfaceContact, surface: &SurfaceModel, g: Grains, set: &Setting) -> Contact {
    let h = sc.hit;
    let (b, mo) = (&g.bodies[h.grain as usize], &g.motion[h.grain as usize]);
    let radius = if surface.curvature_radius.is_finite() { harmonic(b.r, Some(surface.curvature_radius)) } else { b.r };
    let props = PairProperties { youngs: surface.moduli.0, shear: surface.moduli.1, radius, mass: b.m };
    let state = geometry::sphere_wall(h.overlap, h.normal, b.r, mo.u, mo.w);
    let beta = match &set.model.wet {
        None => set.law.beta(),
        Some(wet) => {
            if sc.damping.is_nan() {
                let approach = (-state.relative_velocity.dot(&state.normal)).max(0.0);
                sc.damping = wet.beta(b.m_wet, approach, props.radius);
            }
            sc.damping
        }
    };
    let scale = dashpot_scale(mo.rate, 0.0);
    let force = set.law.pair_force_damped(&props, &state, &mut sc.spring, set.dt, beta * scale);
    Contact { i: h.grain, j: None, overlap: h.overlap, r_min: b.r, force, dashpots: unscaled(force.dashpots, scale) }
}

/// Computes the Hertz–Mindlin force of every candidate pair (supplement eqs. 22–30) and adds it
/// into the grains' force and torque accumulators; `D` is the case's detector.
#[allow(clippy::too_many_arguments)]
pub fn hertz_mindlin_system<D: Candidates + Resource + Component<Mutability = Mutable>>(
    clock: Res<Clock>,
    model: Res<ContactModel>,
    mut detector: ResMut<D>,
    periodic: Res<Periodic>,
    mut log: Option<ResMut<ContactLog>>,
    mut tally: Option<ResMut<ContactTally>>,
    mut fault: ResMut<Fault>,
    mut scratch: Local<Scratch>,
    mut threads: StepThreads,
    mut carried: ResMut<DashpotRates>,
    mut times: Option<ResMut<StageTimes>>,
    mut surfaces: Option<ResMut<SurfaceScene>>,
    mut q: Query<
        (&ParticleId, &Position, &Velocity, &Spin, &Sphere, Option<&AddedMass>, &mut Force, &mut Torque),
        Without<Fixed>,
    >,
    bed: Query<(&ParticleId, &Position, &Sphere), With<Fixed>>,
) {
    let begun = start(&mut times);
    let s = &mut *scratch;
    let n = q.iter().len() + bed.iter().len();
    carried.0.resize(n, 0.0);
    // Fixed grains never move, and no grain changes its size or mass: those are copied once
    // (again if the step changes, which the dashpot rates depend on), and only the moving
    // grains' positions and velocities at every step.
    if s.bodies.len() != n || s.dt != clock.dt {
        s.bodies.resize(n, Body::default());
        s.rates.resize(n, RatePerDashpot::default());
        s.motion.resize(n, Motion::default());
        s.centres.resize(n, [0.0; 4]);
        s.dt = clock.dt;
        s.sink = (0..n as u32).collect();
        for (id, x, sph) in &bed {
            let r = 0.5 * sph.diameter;
            s.bodies[id.0 as usize] = Body { r, m: sph.mass, m_wet: sph.mass, fixed: true };
            s.sink[id.0 as usize] = n as u32;
            s.rates[id.0 as usize] = RatePerDashpot::default();
            s.motion[id.0 as usize] = Motion::default();
            s.centres[id.0 as usize] = [x.0.x, x.0.y, x.0.z, r];
        }
        for (id, _, _, _, sph, added, _, _) in &q {
            let m_wet = sph.mass + added.map_or(0.0, |a| a.mass);
            let r = 0.5 * sph.diameter;
            s.bodies[id.0 as usize] = Body { r, m: sph.mass, m_wet, fixed: false };
            s.rates[id.0 as usize] = rate_per_dashpot(m_wet, sph.mass, r, clock.dt);
            s.centres[id.0 as usize][3] = r;
        }
    }
    let (workers, threads) = threads.get();
    for (ids, x, u, w, _, _, _, _) in q.contiguous_iter_mut().expect(TABLES) {
        let n = ids.len();
        let copy = |(x, u, w, mo, c, rate): MotionRows, _| {
            for k in 0..x.len() {
                (mo[k].u, mo[k].w, mo[k].rate) = (u[k].0, w[k].0, rate[k]);
                (c[k][0], c[k][1], c[k][2]) = (x[k].0.x, x[k].0.y, x[k].0.z);
            }
        };
        match id_range(ids) {
            Some(a) => {
                let b = a + n;
                let rows = (x, u, w, &mut s.motion[a..b], &mut s.centres[a..b], &carried.0[a..b]);
                workers.rows(rows, n, threads_for(n, threads), copy);
            }
            None => {
                for (k, id) in ids.iter().enumerate() {
                    let i = id.0 as usize;
                    let (mo, c) = (&mut s.motion[i..=i], &mut s.centres[i..=i]);
                    copy((&x[k..=k], &u[k..=k], &w[k..=k], mo, c, &carried.0[i..=i]), 0);
                }
            }
        }
    }
    let step = clock.step;
    let set = Setting {
        model: &model,
        law: model.law.prepare(),
        periodic: *periodic,
        dt: clock.dt,
        logging: log.is_some(),
        tally: tally.is_some(),
    };
    let pairs = detector.as_mut().candidates_mut();
    let threads = model.threads.min(pairs.len() / MIN_PAIRS_PER_THREAD).max(1);
    // The list's blocks are dealt into lanes, each summed on its own (each pair owns its
    // spring, so no two threads write the same one), and the lanes added in order. The lanes
    // depend on the case's thread setting only (at least two), not on how many threads a step
    // uses: one and two threads give the same result to the bit.
    let lanes = model.threads.max(MIN_LANES);
    s.sums.resize_with(lanes, Sums::default);
    let grains = Grains { centres: &s.centres, motion: &s.motion, bodies: &s.bodies, sink: &s.sink };
    let set = &set;
    workers.deal(pairs, BLOCK, &mut s.sums, threads, |lane, sums| sums.walk(lane, grains, set, step));
    let total = &mut s.sums[0];
    if let Some(scene) = surfaces.as_deref_mut() {
        let SurfaceScene { contacts, models, .. } = scene;
        for sc in contacts.iter_mut() {
            let c = surface_contact(sc, &models[sc.hit.surface as usize], grains, set);
            total.take(&c, grains, set, step);
        }
    }
    if let Some(c) = s.sums.iter().find_map(|p| p.too_deep) {
        let a = &s.bodies[c.i as usize];
        let b = c.j.map(|j| s.bodies[j as usize]);
        let moving = b.filter(|b| !b.fixed);
        // A fixed grain's motion is zero, as a wall's.
        let closing = (s.motion[c.i as usize].u - c.j.map_or(Vec3::zeros(), |j| s.motion[j as usize].u)).norm();
        let m_star = harmonic(a.m, moving.map(|b| b.m));
        let r_star = harmonic(a.r, b.map(|b| b.r));
        // A wall's contact does not say which wall: the first one's modulus stands for all.
        let e_star =
            if b.is_some() { model.moduli.0 } else { model.walls.first().map_or(model.moduli.0, |w| w.moduli.0) };
        let cause = deep_overlap_cause(clock.dt, m_star, r_star, e_star, closing, c.r_min, model.max_overlap_ratio);
        fault.raise(FaultKind::Unstable {
            particle: c.i,
            step,
            time: clock.time,
            cause: format!(
                "contact overlap {:.3e} m is {:.0} % of the radius {:.3e} m (with {}), beyond the watchdog's {:.0} %; likely cause: {cause}",
                c.overlap,
                100.0 * c.overlap / c.r_min,
                c.r_min,
                c.j.map_or("a wall or surface".to_string(), |j| format!("particle {j}")),
                100.0 * model.max_overlap_ratio
            ),
        });
    }
    if let Some(log) = log.as_deref_mut() {
        for part in &mut s.sums {
            log.0.append(&mut part.log);
        }
    }
    if let Some(tally) = tally.as_deref_mut() {
        tally.lowest_partner.clear();
        tally.lowest_partner.resize(n, f64::INFINITY);
        tally.touching = s.sums.iter().map(|p| p.touching).sum();
        tally.deepest = s.sums.iter().map(|p| p.deepest).fold(0.0, f64::max);
        for part in &s.sums {
            for (a, b) in tally.lowest_partner.iter_mut().zip(&part.lowest) {
                *a = a.min(*b);
            }
        }
    }
    // The lanes are added grain by grain into the accumulators, which this system is the step's
    // first to write (the schedule clears them only where no contact law runs); this step's
    // dashpot rates are the next step's (a fixed grain's stays zero).
    let hand = |(mut lanes, rates, force, torque, rate): HandRows, _| {
        for k in 0..rates.len() {
            let a = Accumulated::take_summed(lanes.iter_mut().map(|l| &mut l[k]));
            a.hand_to(&rates[k], &mut force[k], &mut torque[k], &mut rate[k]);
        }
    };
    for (ids, _, _, _, _, _, mut force, mut torque) in q.contiguous_iter_mut().expect(TABLES) {
        let (n, force, torque) = (ids.len(), force.bypass_change_detection(), torque.bypass_change_detection());
        match id_range(ids) {
            Some(a) => {
                let b = a + n;
                let lanes = s.sums.iter_mut().map(|l| &mut l.acc[a..b]).collect();
                let rows = (lanes, &s.rates[a..b], force, torque, &mut carried.0[a..b]);
                workers.rows(rows, n, threads_for(n, threads), hand);
            }
            None => {
                for (k, id) in ids.iter().enumerate() {
                    let i = id.0 as usize;
                    let a = Accumulated::take_summed(s.sums.iter_mut().map(|l| &mut l.acc[i]));
                    a.hand_to(&s.rates[i], &mut force[k], &mut torque[k], &mut carried.0[i]);
                }
            }
        }
    }
    Accumulated::take_summed(s.sums.iter_mut().map(|l| &mut l.acc[n]));
    stop(&mut times, begun, |t| &mut t.forces);
}
