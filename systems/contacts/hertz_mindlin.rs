//! Hertz–Mindlin forces from the pairs Rapier detected, with the tangential springs kept in our
//! own map keyed by the pair (Rapier keeps only a `u32` per manifold).

use super::bridge::{RapierScene, Tag, pair_accepted};
use super::periodic::Periodic;
use crate::contact::{
    ContactLaw, ContactState, ElasticMaterial, PairProperties, effective_shear, effective_youngs, harmonic,
};
use crate::math::Vec3;
use crate::systems::components::{Fixed, Force, ParticleId, Position, Sphere, Spin, Torque, Velocity};
use crate::systems::resources::{Clock, Fault, FaultKind};
use crate::systems::stage_times::{StageTimes, start, stop};
use bevy_ecs::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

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
}

/// Effective moduli (E*, G*) [Pa] of a grain of material `a` against `b` (`None`: rigid),
/// computed once when the scene is built rather than per contact.
pub fn moduli(a: &ElasticMaterial, b: Option<&ElasticMaterial>) -> (f64, f64) {
    (effective_youngs(a, b), effective_shear(a, b))
}

/// Multiply-shift hasher for the pair keys: fast, and the same on every run.
#[derive(Default)]
pub struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ *b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, k: u64) {
        self.0 = (k ^ (k >> 29)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    }
}

/// Tangential springs [m] by pair, with the step each was last in contact.
#[derive(Resource, Default)]
pub struct SpringHistory {
    springs: HashMap<u64, (Vec3, u64), BuildHasherDefault<PairHasher>>,
}

impl SpringHistory {
    /// Springs currently held (one per open contact).
    pub fn len(&self) -> usize {
        self.springs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.springs.is_empty()
    }
}

const WALL_KEY: u64 = 1 << 63;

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

#[derive(Clone, Copy, Default)]
struct Body {
    x: Vec3,
    u: Vec3,
    w: Vec3,
    r: f64,
    m: f64,
    fixed: bool,
}

/// Accumulators of one step, reused between steps.
#[derive(Default)]
pub struct Scratch {
    bodies: Vec<Body>,
    force: Vec<Vec3>,
    torque: Vec<Vec3>,
}

/// Computes the Hertz–Mindlin force of every detected contact (supplement eqs. 22–30) and adds it
/// into the grains' force and torque accumulators.
#[allow(clippy::too_many_arguments)]
pub fn hertz_mindlin_system(
    clock: Res<Clock>,
    model: Res<ContactModel>,
    scene: Res<RapierScene>,
    periodic: Res<Periodic>,
    mut springs: ResMut<SpringHistory>,
    mut log: Option<ResMut<ContactLog>>,
    mut fault: ResMut<Fault>,
    mut scratch: Local<Scratch>,
    mut times: Option<ResMut<StageTimes>>,
    mut q: Query<(&ParticleId, &Position, &Velocity, &Spin, &Sphere, Has<Fixed>, &mut Force, &mut Torque)>,
) {
    let begun = start(&mut times);
    let s = &mut *scratch;
    let n = q.iter().len();
    s.bodies.resize(n, Body::default());
    s.force.clear();
    s.force.resize(n, Vec3::zeros());
    s.torque.clear();
    s.torque.resize(n, Vec3::zeros());
    for (id, x, u, w, sph, fixed, _, _) in &q {
        s.bodies[id.0 as usize] = Body { x: x.0, u: u.0, w: w.0, r: 0.5 * sph.diameter, m: sph.mass, fixed };
    }
    let (step, dt) = (clock.step, clock.dt);
    let (pp_youngs, pp_shear) = model.moduli;
    let mass_of = |b: &Body| (!b.fixed).then_some(b.m);

    for pair in scene.narrow.contact_pairs() {
        // Pairs the hook refused stay in Rapier's graph (with no manifold): apply the same rule
        // from the tags rather than reading the manifolds, which costs two cache misses a pair.
        let (ta, tb) = (scene.tag(pair.collider1), scene.tag(pair.collider2));
        if !pair_accepted(ta, tb) {
            continue;
        }
        let (props, state, i, j, key) = match (ta.wall, tb.wall) {
            (true, true) => continue,
            (true, false) | (false, true) => {
                let (wall, grain) = if ta.wall { (ta, tb) } else { (tb, ta) };
                let wm = &model.walls[wall.index as usize];
                let b = s.bodies[grain.index as usize];
                let overlap = b.r - (b.x - wm.point).dot(&wm.normal);
                if overlap <= 0.0 {
                    continue;
                }
                let normal = -wm.normal;
                let arm_i = b.r - 0.5 * overlap;
                let props = PairProperties { youngs: wm.moduli.0, shear: wm.moduli.1, radius: b.r, mass: b.m };
                let state = ContactState {
                    normal,
                    overlap,
                    arm_i,
                    arm_j: 0.0,
                    relative_velocity: -(b.u + b.w.cross(&(normal * arm_i))),
                    relative_spin: b.w,
                };
                (props, state, grain.index, None, WALL_KEY | (wall.index as u64) << 32 | grain.index as u64)
            }
            (false, false) => {
                let (real, other): (Tag, Tag) = if ta.image == 0 { (ta, tb) } else { (tb, ta) };
                let (bi, bj) = (s.bodies[real.index as usize], s.bodies[other.index as usize]);
                let xj = bj.x + periodic.image_offset(bj.x, other.image);
                let d = xj - bi.x;
                let dist = d.norm();
                let overlap = bi.r + bj.r - dist;
                if overlap <= 0.0 {
                    continue;
                }
                let normal = d / dist;
                let (arm_i, arm_j) = (bi.r - 0.5 * overlap, bj.r - 0.5 * overlap);
                let vi = bi.u + bi.w.cross(&(normal * arm_i));
                let vj = bj.u + bj.w.cross(&(-normal * arm_j));
                let mass = match (mass_of(&bi), mass_of(&bj)) {
                    (Some(a), b) => harmonic(a, b),
                    (None, Some(b)) => b,
                    (None, None) => continue,
                };
                let props =
                    PairProperties { youngs: pp_youngs, shear: pp_shear, radius: harmonic(bi.r, Some(bj.r)), mass };
                let state = ContactState {
                    normal,
                    overlap,
                    arm_i,
                    arm_j,
                    relative_velocity: vj - vi,
                    relative_spin: bi.w - bj.w,
                };
                let (lo, hi) = (real.index.min(other.index) as u64, real.index.max(other.index) as u64);
                (props, state, real.index, Some(other.index), lo << 32 | hi)
            }
        };
        let r_min = j.map_or(s.bodies[i as usize].r, |j| s.bodies[i as usize].r.min(s.bodies[j as usize].r));
        if state.overlap > model.max_overlap_ratio * r_min {
            fault.raise(FaultKind::Unstable {
                particle: i,
                step,
                time: clock.time,
                cause: format!(
                    "contact overlap {:.3e} m is {:.0} % of the radius {:.3e} m (with {}): grains placed overlapping, or the DEM step too long for these speeds and this stiffness (lower time.step or raise time.dem_substeps)",
                    state.overlap,
                    100.0 * state.overlap / r_min,
                    r_min,
                    j.map_or("a wall".to_string(), |j| format!("particle {j}"))
                ),
            });
        }
        let entry = springs.springs.entry(key).or_insert((Vec3::zeros(), step));
        entry.1 = step;
        let f = model.law.pair_force(&props, &state, &mut entry.0, dt);
        s.force[i as usize] += f.on_i;
        s.torque[i as usize] += f.torque_i;
        if let Some(j) = j {
            s.force[j as usize] -= f.on_i;
            s.torque[j as usize] += f.torque_j;
        }
        if let Some(log) = log.as_deref_mut() {
            log.0.push(ContactRecord {
                step,
                i,
                j,
                overlap: state.overlap,
                normal_force: f.normal,
                force_on_i: f.on_i,
            });
        }
    }
    // A contact that opened this step forgets its spring.
    springs.springs.retain(|_, (_, last)| *last == step);
    for (id, _, _, _, _, _, mut force, mut torque) in &mut q {
        force.0 += s.force[id.0 as usize];
        torque.0 += s.torque[id.0 as usize];
    }
    stop(&mut times, begun, |t| &mut t.forces);
}
