//! The Rapier bridge: the one place where glam vectors (Rapier's math types) meet the project's
//! nalgebra vectors, and where Rapier's state lives.

use super::periodic::Periodic;
use crate::math::Vec3;
use crate::systems::components::{Fixed, ParticleId, Position, Sphere};
use bevy_ecs::prelude::*;
use rapier3d_f64::math::Vector as GlamVec;
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ActiveHooks, BroadPhaseBvh, ColliderBuilder, ColliderHandle, ColliderSet, CollisionPipeline,
    IslandManager, NarrowPhase, PairFilterContext, PhysicsHooks, RigidBodySet, SharedShape, SolverFlags,
};

fn to_glam(v: Vec3) -> GlamVec {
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

/// Which detected pairs are contacts for the DEM; none goes to Rapier's solver.
struct DemHooks;

impl PhysicsHooks for DemHooks {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        let a = Tag::decode(ctx.colliders[ctx.collider1].user_data);
        let b = Tag::decode(ctx.colliders[ctx.collider2].user_data);
        let accept = match (a.wall, b.wall) {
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
        };
        accept.then_some(SolverFlags::empty())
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
    /// Extra reach of the detection [m], so pairs are found before they touch.
    prediction: f64,
}

impl RapierScene {
    /// Colliders for `grains` (id, centre, diameter, fixed) and the walls `(point, unit normal)`.
    pub fn new(grains: &[(u32, Vec3, f64, bool)], walls: &[(Vec3, Vec3)], periodic: &Periodic) -> Self {
        let mut colliders = ColliderSet::new();
        let flags = |c: ColliderBuilder| {
            c.active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS).active_collision_types(ActiveCollisionTypes::all())
        };
        let mut handles = vec![Vec::new(); grains.len()];
        let mut d_min = f64::MAX;
        for &(id, x, d, fixed) in grains {
            d_min = d_min.min(d);
            let mut hs = Vec::new();
            for image in std::iter::once(0).chain(periodic.images().iter().copied()) {
                let at = x + periodic.image_offset(x, image);
                let tag = Tag { index: id, image, wall: false, fixed };
                hs.push(colliders.insert(
                    flags(ColliderBuilder::ball(0.5 * d)).translation(to_glam(at)).user_data(tag.encode()).build(),
                ));
            }
            handles[id as usize] = hs;
        }
        for (w, &(p, n)) in walls.iter().enumerate() {
            let tag = Tag { index: w as u32, image: 0, wall: true, fixed: true };
            let c = ColliderBuilder::new(SharedShape::halfspace(to_glam(n)))
                .translation(to_glam(p))
                .user_data(tag.encode());
            colliders.insert(flags(c).build());
        }
        RapierScene {
            bodies: RigidBodySet::new(),
            colliders,
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            pipeline: CollisionPipeline::new(),
            handles,
            prediction: 0.1 * d_min,
        }
    }

    /// The tag of a collider.
    pub fn tag(&self, h: ColliderHandle) -> Tag {
        Tag::decode(self.colliders[h].user_data)
    }
}

/// Moves every mobile grain's colliders to its current position.
pub fn sync_colliders(
    mut scene: ResMut<RapierScene>,
    periodic: Res<Periodic>,
    q: Query<(&ParticleId, &Position), (With<Sphere>, Without<Fixed>)>,
) {
    let scene = &mut *scene;
    for (id, x) in &q {
        for (image, h) in scene.handles[id.0 as usize].iter().enumerate() {
            let at = x.0 + periodic.image_offset(x.0, periodic_image(&periodic, image));
            scene.colliders[*h].set_translation(to_glam(at));
        }
    }
}

fn periodic_image(p: &Periodic, slot: usize) -> u8 {
    if slot == 0 { 0 } else { p.images()[slot - 1] }
}

/// Runs Rapier's broad and narrow phase on the current collider positions.
pub fn detect_contacts(mut scene: ResMut<RapierScene>) {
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
}
