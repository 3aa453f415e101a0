//! The Rapier bridge: the one place where glam vectors (Rapier's math types) meet the project's
//! nalgebra vectors, and where Rapier's state lives.
//!
//! Rapier sees the scene in units of the smallest grain diameter. Its broad phase fattens every
//! box by a skin of 4 % of its length unit, which is fixed at 1 for the collision-only pipeline:
//! in metres, millimetre grains would all sit within one skin of each other and every pair of
//! colliders would be tracked. Scaled, the skin is 4 % of a diameter.

use super::periodic::Periodic;
use crate::math::Vec3;
use crate::systems::components::{Fixed, ParticleId, Position, Sphere};
use crate::systems::stage_times::{StageTimes, start, stop};
use bevy_ecs::prelude::*;
use rapier3d_f64::math::Vector as GlamVec;
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ActiveHooks, BroadPhaseBvh, ColliderBuilder, ColliderHandle, ColliderSet, CollisionPipeline,
    IslandManager, NarrowPhase, PairFilterContext, PhysicsHooks, RigidBodySet, SharedShape, SolverFlags,
};

/// A position [m] in Rapier's units (`scale` = 1 / smallest diameter [1/m]).
fn to_rapier(v: Vec3, scale: f64) -> GlamVec {
    GlamVec::new(v.x * scale, v.y * scale, v.z * scale)
}

/// A direction (unitless) for Rapier.
fn direction(v: Vec3) -> GlamVec {
    GlamVec::new(v.x, v.y, v.z)
}

/// What a collider stands for, packed into Rapier's `user_data`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tag {
    /// Particle id, or wall index.
    pub index: u32,
    /// 0 for the grain itself, 1..=3 for a periodic image.
    pub image: u8,
    pub wall: bool,
    pub fixed: bool,
}

impl Tag {
    fn encode(self) -> u128 {
        self.index as u128 | (self.image as u128) << 32 | (self.wall as u128) << 40 | (self.fixed as u128) << 41
    }

    pub fn decode(d: u128) -> Tag {
        Tag { index: d as u32, image: (d >> 32) as u8, wall: (d >> 40) & 1 == 1, fixed: (d >> 41) & 1 == 1 }
    }
}

/// Whether a pair of colliders can be a DEM contact: not two walls, not a wall with an image or
/// a fixed grain, not two images, not two fixed grains, and of the two copies of a pair across a
/// periodic face only the one whose real grain has the smaller id.
pub fn pair_accepted(a: Tag, b: Tag) -> bool {
    match (a.wall, b.wall) {
        (true, true) => false,
        (true, false) => b.image == 0 && !b.fixed,
        (false, true) => a.image == 0 && !a.fixed,
        (false, false) => {
            let both_fixed = a.fixed && b.fixed;
            match (a.image, b.image) {
                (0, 0) => !both_fixed,
                // A pair across a periodic face shows up twice (i with j's image, j with i's):
                // keep the one whose real grain has the smaller id.
                (0, _) => !both_fixed && a.index < b.index,
                (_, 0) => !both_fixed && b.index < a.index,
                _ => false,
            }
        }
    }
}

/// Rapier's broad phase finds the candidate pairs (boxes within the detection margin) and keeps
/// them in its contact graph; this hook then refuses every pair its narrow phase and solver: the
/// Hertz–Mindlin system recomputes the exact geometry of each sphere pair itself (applying
/// [`pair_accepted`] to the tags), so a manifold would be built and never read. Refusing them
/// cut detection time by about a fifth.
struct DemHooks;

impl PhysicsHooks for DemHooks {
    fn filter_contact_pair(&self, _: &PairFilterContext) -> Option<SolverFlags> {
        None
    }
}

/// Rapier's collision state: one collider per grain (and per periodic image), one per wall.
#[derive(Resource)]
pub struct RapierScene {
    bodies: RigidBodySet,
    pub colliders: ColliderSet,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    pub narrow: NarrowPhase,
    pipeline: CollisionPipeline,
    /// Collider handles per particle id: the grain, then its images.
    handles: Vec<Vec<ColliderHandle>>,
    /// Extra reach of the detection, in Rapier's units, so pairs are found before they touch.
    prediction: f64,
    /// Distance from a periodic face within which a grain's images are live [m].
    image_reach: f64,
    /// Rapier length unit per metre: 1 / smallest diameter [1/m].
    scale: f64,
    /// Where each grain was when its colliders last moved [m].
    synced: Vec<Vec3>,
    /// How far a grain may move before its colliders follow [m].
    lag: f64,
    /// Tags by collider index: a compact copy of `user_data`, read for every pair every step.
    tags: Vec<Tag>,
}

impl RapierScene {
    /// Colliders for `grains` (id, centre, diameter, fixed) and the walls `(point, unit normal)`.
    pub fn new(grains: &[(u32, Vec3, f64, bool)], walls: &[(Vec3, Vec3)], periodic: &Periodic) -> Self {
        let mut colliders = ColliderSet::new();
        let flags = |c: ColliderBuilder| {
            c.active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS).active_collision_types(ActiveCollisionTypes::all())
        };
        let mut handles = vec![Vec::new(); grains.len()];
        let d_min = grains.iter().map(|g| g.2).fold(f64::MAX, f64::min);
        let d_max = grains.iter().map(|g| g.2).fold(0.0, f64::max);
        let scale = 1.0 / d_min;
        let prediction = DETECTION_MARGIN * d_min;
        // An image can touch a grain across the face only if its own grain lies within one
        // largest diameter (plus the margin) of that face.
        let image_reach = d_max + 2.0 * prediction;
        for &(id, x, d, fixed) in grains {
            let mut hs = Vec::new();
            for image in std::iter::once(0).chain(periodic.images().iter().copied()) {
                let at = x + periodic.image_offset(x, image);
                let tag = Tag { index: id, image, wall: false, fixed };
                let live = image == 0 || image_live(periodic, x, image, image_reach);
                let c = flags(ColliderBuilder::ball(0.5 * d * scale))
                    .translation(to_rapier(at, scale))
                    .user_data(tag.encode())
                    .enabled(live);
                hs.push(colliders.insert(c.build()));
            }
            handles[id as usize] = hs;
        }
        for (w, &(p, n)) in walls.iter().enumerate() {
            let tag = Tag { index: w as u32, image: 0, wall: true, fixed: true };
            let c = ColliderBuilder::new(SharedShape::halfspace(direction(n)))
                .translation(to_rapier(p, scale))
                .user_data(tag.encode());
            colliders.insert(flags(c).build());
        }
        let tags = {
            let mut t = vec![Tag { index: u32::MAX, image: 0, wall: true, fixed: true }; colliders.len() + 1];
            for (h, c) in colliders.iter() {
                let i = h.into_raw_parts().0 as usize;
                if i >= t.len() {
                    t.resize(i + 1, t[0]);
                }
                t[i] = Tag::decode(c.user_data);
            }
            t
        };
        RapierScene {
            bodies: RigidBodySet::new(),
            colliders,
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            pipeline: CollisionPipeline::new(),
            handles,
            prediction: prediction * scale,
            image_reach: image_reach + 2.0 * LAG_FRACTION * prediction,
            scale,
            tags,
            synced: grains.iter().map(|g| g.1).collect(),
            lag: LAG_FRACTION * prediction,
        }
    }

    /// The tag of a collider.
    pub fn tag(&self, h: ColliderHandle) -> Tag {
        self.tags[h.into_raw_parts().0 as usize]
    }
}

/// Moves every mobile grain's colliders to its current position.
pub fn sync_colliders(
    mut scene: ResMut<RapierScene>,
    periodic: Res<Periodic>,
    mut times: Option<ResMut<StageTimes>>,
    q: Query<(&ParticleId, &Position), (With<Sphere>, Without<Fixed>)>,
) {
    let begun = start(&mut times);
    let scene = &mut *scene;
    let scale = scene.scale;
    for (id, x) in &q {
        let i = id.0 as usize;
        // Lazy sync: a collider moves only once its grain has strayed `lag` from where Rapier
        // last saw it (or crossed the box middle, which flips its images). Rapier then re-checks
        // only the pairs of moved colliders. Exactness is untouched: forces use the true positions,
        // and Rapier finds every pair within `prediction - 2 lag` of touching.
        let last = scene.synced[i];
        let flipped = periodic.image_offset(x.0, 3) != periodic.image_offset(last, 3);
        if (x.0 - last).norm_squared() <= scene.lag * scene.lag && !flipped {
            continue;
        }
        scene.synced[i] = x.0;
        for (slot, h) in scene.handles[i].iter().enumerate() {
            let image = periodic_image(&periodic, slot);
            let c = &mut scene.colliders[*h];
            if image != 0 {
                // Images far from a face are switched off: they could touch nothing, and would
                // only crowd Rapier's pair lists (each other, mostly).
                let live = image_live(&periodic, x.0, image, scene.image_reach);
                if live != c.is_enabled() {
                    c.set_enabled(live);
                }
                if !live {
                    continue;
                }
            }
            c.set_translation(to_rapier(x.0 + periodic.image_offset(x.0, image), scale));
        }
    }
    stop(&mut times, begun, |t| &mut t.sync);
}

/// Detection margin as a fraction of the smallest diameter: pairs are found this much before they
/// touch. Small, because every pair Rapier holds costs time every step.
const DETECTION_MARGIN: f64 = 0.02;

/// Lag of the lazy sync as a fraction of the detection margin: two lagging grains close the gap
/// Rapier sees by at most twice this, which must stay below the margin.
const LAG_FRACTION: f64 = 0.25;

/// Whether image `image` of a grain at `x` can reach a grain on the other side of its faces.
fn image_live(p: &Periodic, x: Vec3, image: u8, reach: f64) -> bool {
    let near = |b: Option<(f64, f64)>, c: f64| b.is_some_and(|(lo, hi)| c - lo < reach || hi - c < reach);
    (image & 1 == 0 || near(p.x, x.x)) && (image & 2 == 0 || near(p.y, x.y))
}

fn periodic_image(p: &Periodic, slot: usize) -> u8 {
    if slot == 0 { 0 } else { p.images()[slot - 1] }
}

/// Runs Rapier's broad and narrow phase on the current collider positions.
pub fn detect_contacts(mut scene: ResMut<RapierScene>, mut times: Option<ResMut<StageTimes>>) {
    let begun = start(&mut times);
    let s = &mut *scene;
    s.pipeline.step(
        s.prediction,
        &mut s.islands,
        &mut s.broad,
        &mut s.narrow,
        &mut s.bodies,
        &mut s.colliders,
        &DemHooks,
        &(),
    );
    stop(&mut times, begun, |t| &mut t.detect);
}
