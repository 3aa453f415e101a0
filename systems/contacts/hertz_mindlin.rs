//! Hertz–Mindlin forces of the candidate pairs the case's detector found, with each pair's
//! tangential spring kept beside it.

use super::candidates::Candidates;
use super::pair_list::{Candidate, PairKey};
use super::periodic::Periodic;
use super::surfaces::{SurfaceModel, SurfaceScene};
use super::workers::Workers;
use crate::contact::{
    ContactLaw, ElasticMaterial, PairForce, deep_overlap_cause, PairProperties, PreparedLaw, RealisedRestitution, dashpot_rate,
    dashpot_scale, effective_shear, effective_youngs, geometry, harmonic, impact_stokes_number,
    legendre_restitution_log,
};
use crate::math::Vec3;
use crate::surface::SurfaceContact;
use crate::systems::components::{AddedMass, Fixed, Force, ParticleId, Position, Sphere, Spin, Torque, Velocity};
use crate::systems::resources::{Clock, Fault, FaultKind};
use crate::systems::stage_times::{StageTimes, start, stop};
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

/// Below this many candidate pairs per thread, starting a thread costs more than it saves.
const MIN_PAIRS_PER_THREAD: usize = 4096;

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

#[derive(Clone, Copy, Default)]
struct Body {
    u: Vec3,
    w: Vec3,
    r: f64,
    m: f64,
    /// Mass with the added mass of the liquid it drags [kg] (the wet Stokes number's, and the
    /// translational inertia its dashpots act on).
    m_wet: f64,
    fixed: bool,
    /// See [`rate_per_dashpot`]; zero for a fixed grain.
    rate_per_dashpot: (f64, f64),
}

impl Body {
    /// Dashpot rate times the step [-] that one contact with dashpots `(gamma_n, gamma_t)`
    /// [kg/s] adds to this grain (zero for a fixed grain, which does not move).
    #[inline]
    fn dashpot_rate_step(&self, dashpots: (f64, f64)) -> f64 {
        dashpots.0 * self.rate_per_dashpot.0 + dashpots.1 * self.rate_per_dashpot.1
    }
}

/// Dashpot rate times the step per unit normal and tangential dashpot [1/kg], for a grain of
/// translational inertia `m_wet` [kg], mass `m` [kg] and radius `r` [m] at the step `dt` [s].
/// The lever arm is taken as the radius (it is `r - delta/2`): high by at most the overlap's
/// fraction of the radius, which errs on the stable side.
fn rate_per_dashpot(m_wet: f64, m: f64, r: f64, dt: f64) -> (f64, f64) {
    let moment = 0.4 * m * r * r;
    (dt * dashpot_rate(1.0, 0.0, m_wet, moment, r), dt * dashpot_rate(0.0, 1.0, m_wet, moment, r))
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
    bodies: Vec<Body>,
    /// One set of sums per lane (see the system).
    sums: Vec<Sums>,
    /// Threads besides this one, kept between steps.
    workers: Workers,
}

/// Force and torque sums of one walk through (part of) the candidate list.
#[derive(Default)]
struct Sums {
    /// [N] by grain.
    force: Vec<Vec3>,
    /// [N m] by grain.
    torque: Vec<Vec3>,
    /// Summed dashpot rate times the step [-] by grain.
    rate: Vec<f64>,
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

impl Sums {
    /// Adds another lane's force, torque and rate sums into these.
    fn add(&mut self, other: &Sums) {
        for (a, b) in self.force.iter_mut().zip(&other.force) {
            *a += b;
        }
        for (a, b) in self.torque.iter_mut().zip(&other.torque) {
            *a += b;
        }
        for (a, b) in self.rate.iter_mut().zip(&other.rate) {
            *a += b;
        }
    }

    /// Walks the candidates of `blocks`, adding each contact's force and torques into the sums
    /// (zeroed first).
    fn walk(
        &mut self,
        blocks: &mut [&mut [Candidate]],
        centres: &[[f64; 4]],
        bodies: &[Body],
        set: &Setting,
        step: u64,
    ) {
        let n = bodies.len();
        self.force.clear();
        self.force.resize(n, Vec3::zeros());
        self.torque.clear();
        self.torque.resize(n, Vec3::zeros());
        self.rate.clear();
        self.rate.resize(n, 0.0);
        self.log.clear();
        self.too_deep = None;
        self.lowest.clear();
        self.touching = 0;
        self.deepest = 0.0;
        if set.tally {
            self.lowest.resize(n, f64::INFINITY);
        }
        for pair in blocks.iter_mut().flat_map(|b| b.iter_mut()) {
            let Some(c) = contact(pair, centres, bodies, set) else { continue };
            self.take(&c, centres, bodies, set, step);
        }
    }

    /// Adds contact `c`'s force, torques and rates into the sums, and notes what the step keeps
    /// of it.
    #[inline]
    fn take(&mut self, c: &Contact, centres: &[[f64; 4]], bodies: &[Body], set: &Setting, step: u64) {
        if self.too_deep.is_none() && c.overlap > set.model.max_overlap_ratio * c.r_min {
            self.too_deep = Some(*c);
        }
        let f = c.force;
        self.force[c.i as usize] += f.on_i;
        self.torque[c.i as usize] += f.torque_i;
        self.rate[c.i as usize] += c.rates.0;
        if let Some(j) = c.j {
            self.force[j as usize] -= f.on_i;
            self.torque[j as usize] += f.torque_j;
            self.rate[j as usize] += c.rates.1;
        }
        if set.tally {
            self.touching += 1;
            self.deepest = self.deepest.max(c.overlap / c.r_min);
            let low = |k: Option<u32>| match k {
                Some(k) if !bodies[k as usize].fixed => centres[k as usize][2],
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
    /// The contact's unscaled dashpot rates times the step on i and on j [-].
    rates: (f64, f64),
}

/// What every pair's force needs to know of the step.
struct Setting<'a> {
    model: &'a ContactModel,
    law: PreparedLaw,
    periodic: Periodic,
    dt: f64,
    /// Each grain's summed dashpot rate times the step at the last step [-].
    rates: &'a [f64],
    /// Whether each contact is recorded.
    logging: bool,
    /// Whether each grain's lowest partner is kept.
    tally: bool,
}

/// The contact of candidate `pair` (supplement eqs. 22–30) and its advanced spring, or `None`
/// (its spring zeroed: a contact that opened forgets it) when the two are apart.
#[inline]
fn contact(pair: &mut Candidate, centres: &[[f64; 4]], bodies: &[Body], set: &Setting) -> Option<Contact> {
    let model = set.model;
    let (props, state, i, j, r_min, m_wet) = match pair.key {
        PairKey::Wall { grain, wall } => {
            let wm = &model.walls[wall as usize];
            let c = &centres[grain as usize];
            let overlap = c[3] - (Vec3::new(c[0], c[1], c[2]) - wm.point).dot(&wm.normal);
            if overlap <= 0.0 {
                pair.part();
                return None;
            }
            let b = bodies[grain as usize];
            let props = PairProperties { youngs: wm.moduli.0, shear: wm.moduli.1, radius: b.r, mass: b.m };
            let state = geometry::sphere_wall(overlap, wm.normal, b.r, b.u, b.w);
            (props, state, grain, None, b.r, b.m_wet)
        }
        PairKey::Grains(i, j) => {
            // Most candidates are apart: decide that from the compact centres alone.
            let (ci, cj) = (&centres[i as usize], &centres[j as usize]);
            let d = set.periodic.nearest(Vec3::new(cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]));
            let dist2 = d.norm_squared();
            let reach = ci[3] + cj[3];
            if dist2 >= reach * reach {
                pair.part();
                return None;
            }
            let (bi, bj) = (&bodies[i as usize], &bodies[j as usize]);
            // Fixed grains move with no mass of their own: the pair's mass is the mobile one's.
            let (mass, m_wet) = match (bi.fixed, bj.fixed) {
                (false, false) => (harmonic(bi.m, Some(bj.m)), harmonic(bi.m_wet, Some(bj.m_wet))),
                (false, true) => (bi.m, bi.m_wet),
                (true, false) => (bj.m, bj.m_wet),
                (true, true) => return None,
            };
            let (youngs, shear) = model.moduli;
            let props = PairProperties { youngs, shear, radius: harmonic(bi.r, Some(bj.r)), mass };
            let state = geometry::sphere_sphere(d, dist2.sqrt(), bi.r, bi.u, bi.w, bj.r, bj.u, bj.w);
            (props, state, i, Some(j), bi.r.min(bj.r), m_wet)
        }
    };
    let beta = match &model.wet {
        None => set.law.beta(),
        Some(wet) => {
            if pair.damping.is_nan() {
                let approach = (-state.relative_velocity.dot(&state.normal)).max(0.0);
                pair.damping = wet.beta(m_wet, approach, props.radius);
            }
            pair.damping
        }
    };
    // Dashpots are linear in beta: scaling beta scales both (see `crate::contact::stable_damping`).
    let rate_of = |k: Option<u32>| k.map_or(0.0, |k| set.rates[k as usize]);
    let scale = dashpot_scale(rate_of(Some(i)), rate_of(j));
    let force = set.law.pair_force_damped(&props, &state, &mut pair.spring, set.dt, beta * scale);
    let unscale = if scale < 1.0 { 1.0 / scale } else { 1.0 };
    let unscaled = (force.dashpots.0 * unscale, force.dashpots.1 * unscale);
    let rates = (
        bodies[i as usize].dashpot_rate_step(unscaled),
        j.map_or(0.0, |j| bodies[j as usize].dashpot_rate_step(unscaled)),
    );
    Some(Contact { i, j, overlap: state.overlap, r_min, force, rates })
}

/// The Hertz–Mindlin force of a grain's contact with a surface (supplement eqs. 22–30), its
/// spring advanced in place: a wall contact with the surface's local normal, and Hertz's
/// effective radius from the surface's curvature (a ball's; flat for every other shape).
#[inline]
fn surface_contact(sc: &mut SurfaceContact, surface: &SurfaceModel, bodies: &[Body], set: &Setting) -> Contact {
    let h = sc.hit;
    let b = bodies[h.grain as usize];
    let radius = if surface.curvature_radius.is_finite() { harmonic(b.r, Some(surface.curvature_radius)) } else { b.r };
    let props = PairProperties { youngs: surface.moduli.0, shear: surface.moduli.1, radius, mass: b.m };
    let state = geometry::sphere_wall(h.overlap, h.normal, b.r, b.u, b.w);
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
    let scale = dashpot_scale(set.rates[h.grain as usize], 0.0);
    let force = set.law.pair_force_damped(&props, &state, &mut sc.spring, set.dt, beta * scale);
    let unscale = if scale < 1.0 { 1.0 / scale } else { 1.0 };
    let rates = (b.dashpot_rate_step((force.dashpots.0 * unscale, force.dashpots.1 * unscale)), 0.0);
    Contact { i: h.grain, j: None, overlap: h.overlap, r_min: b.r, force, rates }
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
    // Fixed grains never move: copied once, and only the moving ones at every step.
    if s.bodies.len() != n {
        s.bodies.resize(n, Body::default());
        s.centres.resize(n, [0.0; 4]);
        for (id, x, sph) in &bed {
            let r = 0.5 * sph.diameter;
            s.bodies[id.0 as usize] = Body { r, m: sph.mass, m_wet: sph.mass, fixed: true, ..Body::default() };
            s.centres[id.0 as usize] = [x.0.x, x.0.y, x.0.z, r];
        }
    }
    for (id, x, u, w, sph, added, _, _) in &q {
        let m_wet = sph.mass + added.map_or(0.0, |a| a.mass);
        let r = 0.5 * sph.diameter;
        let rate_per_dashpot = rate_per_dashpot(m_wet, sph.mass, r, clock.dt);
        s.bodies[id.0 as usize] = Body { u: u.0, w: w.0, r, m: sph.mass, m_wet, fixed: false, rate_per_dashpot };
        s.centres[id.0 as usize] = [x.0.x, x.0.y, x.0.z, r];
    }
    let step = clock.step;
    carried.0.resize(n, 0.0);
    let set = Setting {
        model: &model,
        law: model.law.prepare(),
        periodic: *periodic,
        dt: clock.dt,
        rates: &carried.0,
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
    let (centres, bodies) = (&s.centres, &s.bodies);
    let set = &set;
    s.workers.deal(pairs, BLOCK, &mut s.sums, threads, |lane, sums| sums.walk(lane, centres, bodies, set, step));
    let (total, rest) = s.sums.split_first_mut().expect("at least one lane");
    for part in rest.iter() {
        total.add(part);
    }
    if let Some(scene) = surfaces.as_deref_mut() {
        let SurfaceScene { contacts, models, .. } = scene;
        for sc in contacts.iter_mut() {
            let c = surface_contact(sc, &models[sc.hit.surface as usize], bodies, set);
            total.take(&c, centres, bodies, set, step);
        }
    }
    // This step's rates are the next step's; lane 0's vector is cleared when it is walked again.
    std::mem::swap(&mut carried.0, &mut s.sums[0].rate);
    if let Some(c) = s.sums.iter().find_map(|p| p.too_deep) {
        let a = &s.bodies[c.i as usize];
        let b = c.j.map(|j| s.bodies[j as usize]);
        let moving = b.filter(|b| !b.fixed);
        let closing = (a.u - moving.map_or(Vec3::zeros(), |b| b.u)).norm();
        let m_star = harmonic(a.m, moving.map(|b| b.m));
        let r_star = harmonic(a.r, b.map(|b| b.r));
        // A wall's contact does not say which wall: the first one's modulus stands for all.
        let e_star = if b.is_some() { model.moduli.0 } else { model.walls.first().map_or(model.moduli.0, |w| w.moduli.0) };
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
    let total = &s.sums[0];
    for (id, _, _, _, _, _, mut force, mut torque) in &mut q {
        force.bypass_change_detection().0 += total.force[id.0 as usize];
        torque.bypass_change_detection().0 += total.torque[id.0 as usize];
    }
    stop(&mut times, begun, |t| &mut t.forces);
}
