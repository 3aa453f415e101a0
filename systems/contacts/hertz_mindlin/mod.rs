//! Hertz–Mindlin forces of the candidate pairs the case's detector found, with each pair's
//! tangential spring kept beside it: the system here; the scene's model and its wet first-touch
//! rule in `../model.rs`, the grains' and sums' memory layout in `layout.rs`, the walk through the
//! candidate list with its four-lane batches in `walk.rs`, a grain against a plane wall or a
//! surface in `boundary.rs`, and what a step keeps of its contacts (records, tally, the fault of
//! a contact too deep) in `records.rs`.

use super::candidates::Candidates;
use super::pair_list::{Candidate, PairKey};
use super::periodic::Periodic;
use super::surfaces::{SurfaceModel, SurfaceScene};
use crate::components::{AddedMass, Fixed, Force, Held, ParticleId, Position, Sphere, Spin, Torque, Velocity};
use crate::resources::{Clock, Fault, FaultKind};
use crate::rows::{TABLES, id_range, threads_for};
use crate::stage_times::{StageTimes, start, stop};
use crate::workers::StepThreads;
use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;
use saltus_kernels::contact::geometry::sphere_sphere_lanes;
use saltus_kernels::contact::lanes::{F64x4, Lane, V3};
use saltus_kernels::contact::{
    ContactState, PairForce, PairLanes, PairProperties, PreparedLaw, dashpot_rate, dashpot_scale, dashpot_scale_lanes,
    deep_overlap_cause, geometry, harmonic,
};
use saltus_kernels::math::Vec3;
use saltus_kernels::surface::SurfaceContact;

mod boundary;
mod layout;
mod records;
mod walk;

pub use super::model::{ContactModel, WallModel, WetDamping, moduli};
use boundary::*;
use layout::*;
pub use layout::{DashpotRates, NewGrains};
use records::overlap_fault;
pub use records::{ContactLog, ContactRecord, ContactTally};
use walk::*;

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

/// Grains per group when a list in key order is dealt by grain (see [`grain_group`]): about as
/// many candidates as a [`BLOCK`] at a few candidates a grain.
const GRAIN_GROUP: u64 = 128;

/// The stretch of a list in key order that begins `rest`: its length and its grain group, the
/// candidates whose first grain (the grain of a wall pair) is in the same group of
/// [`GRAIN_GROUP`] ids (of the same wall). Found by bisection, so cutting costs a few reads a
/// stretch, not a pass over the list.
fn grain_group(rest: &[Candidate]) -> (usize, usize) {
    let (group, end) = match rest[0].key {
        PairKey::Grains(i, _) => {
            let g = i as u64 / GRAIN_GROUP;
            (g, PairKey::Grains(0, 0).packed() + (((g + 1) * GRAIN_GROUP) << 32))
        }
        PairKey::Wall { grain, wall } => {
            let g = grain as u64 / GRAIN_GROUP;
            let next = ((g + 1) * GRAIN_GROUP).min(1 << 32);
            (g, PairKey::Wall { grain: 0, wall }.packed() + next)
        }
    };
    (rest.partition_point(|c| c.key.packed() < end), group as usize)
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

/// Dashpots `(gamma_n, gamma_t)` [kg/s] a contact used at dashpot scale `scale`, before it.
#[inline(always)]
fn unscaled(dashpots: (f64, f64), scale: f64) -> (f64, f64) {
    let unscale = if scale < 1.0 { 1.0 / scale } else { 1.0 };
    (dashpots.0 * unscale, dashpots.1 * unscale)
}

/// Computes the Hertz–Mindlin force of every candidate pair (supplement eqs. 22–30) and adds it
/// into the grains' force and torque accumulators; `D` is the case's detector.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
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
        Held,
    >,
    // Every grain held here (away ones too where a rank keeps them), read only when the
    // grains' constants are copied.
    all: Query<(&ParticleId, &Position, Ref<Sphere>, Option<&AddedMass>, Has<Fixed>)>,
    new_grains: Option<ResMut<NewGrains>>,
) {
    let begun = start(&mut times);
    let s = &mut *scratch;
    // By id over the whole scene: on an MPI rank the queries hold only the grains held there.
    let n = detector.grain_count();
    carried.0.resize(n, 0.0);
    // Fixed grains never move, and no grain changes its size or mass: those are copied once
    // (again if the step changes, which the dashpot rates depend on), and those of grains
    // spawned since (`NewGrains`), and only the moving grains' positions and velocities at
    // every step.
    let fresh = s.bodies.len() != n || s.dt != clock.dt;
    let spawned = new_grains.is_some_and(|mut f| std::mem::take(&mut f.0));
    if fresh {
        s.bodies.resize(n, Body::default());
        s.rates.resize(n, RatePerDashpot::default());
        s.motion.resize(n, Motion::default());
        s.centres.resize(n, [0.0; 4]);
        s.dt = clock.dt;
        s.sink = (0..n as u32).collect();
    }
    if fresh || spawned {
        for (id, x, sph, added, fixed) in &all {
            if !(fresh || sph.is_added()) {
                continue;
            }
            let (i, r) = (id.0 as usize, 0.5 * sph.diameter);
            if fixed {
                s.bodies[i] = Body { r, m: sph.mass, m_wet: sph.mass, fixed: true };
                s.sink[i] = n as u32;
                s.rates[i] = RatePerDashpot::default();
                s.motion[i] = Motion::default();
                s.centres[i] = [x.0.x, x.0.y, x.0.z, r];
            } else {
                let m_wet = sph.mass + added.map_or(0.0, |a| a.mass);
                s.bodies[i] = Body { r, m: sph.mass, m_wet, fixed: false };
                s.rates[i] = rate_per_dashpot(m_wet, sph.mass, r, clock.dt);
                s.centres[i][3] = r;
            }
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
    let in_key_order = detector.in_key_order();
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
    let walk = |lane: &mut [&mut [Candidate]], sums: &mut Sums| sums.walk(lane, grains, set, step);
    // A list in key order is dealt by grain group, so that each grain's contacts are summed in
    // an order fixed by the pairs' keys: the same to the bit in a list that also holds other
    // grains' pairs, or lacks them (a rank's list beside the whole scene's). Otherwise by block.
    if in_key_order {
        workers.deal_stretches(pairs, grain_group, &mut s.sums, threads, walk);
    } else {
        workers.deal(pairs, BLOCK, &mut s.sums, threads, walk);
    }
    let total = &mut s.sums[0];
    if let Some(scene) = surfaces.as_deref_mut() {
        let SurfaceScene { contacts, models, .. } = scene;
        for sc in contacts.iter_mut() {
            let c = surface_contact(sc, &models[sc.hit.surface as usize], grains, set);
            total.take(&c, grains, set, step);
        }
    }
    if let Some(c) = s.sums.iter().find_map(|p| p.too_deep) {
        fault.raise(overlap_fault(&c, &s.bodies, &s.motion, &model, &clock));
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
        tally.firsts.clear();
        tally.firsts.resize(n, 0);
        for part in &s.sums {
            for (a, b) in tally.lowest_partner.iter_mut().zip(&part.lowest) {
                *a = a.min(*b);
            }
            for (a, b) in tally.firsts.iter_mut().zip(&part.firsts) {
                *a += b;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grain_groups_cut_a_sorted_list_where_the_first_grains_group_or_the_wall_changes() {
        let g = GRAIN_GROUP as u32;
        let keys = [
            PairKey::Grains(0, 5),
            PairKey::Grains(g - 1, g + 3),
            PairKey::Grains(g, g + 1),
            PairKey::Grains(3 * g + 2, 3 * g + 9),
            PairKey::Wall { grain: 1, wall: 0 },
            PairKey::Wall { grain: g + 1, wall: 0 },
            PairKey::Wall { grain: 2, wall: 1 },
        ];
        let list: Vec<Candidate> = keys.iter().map(|&k| Candidate::new(k)).collect();
        let mut rest = &list[..];
        let mut cuts = Vec::new();
        while !rest.is_empty() {
            let (len, group) = grain_group(rest);
            cuts.push((len, group));
            rest = &rest[len..];
        }
        assert_eq!(cuts, [(2, 0), (1, 1), (1, 3), (1, 0), (1, 1), (1, 0)]);
    }
}
