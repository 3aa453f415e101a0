//! Contacts with surfaces that are not planes (heightfields, meshes, primitive shapes), through
//! Rapier's narrow phase and its contact hooks.
//!
//! Rapier earns its place here: its shapes, their trees of triangles and its ball-against-shape
//! queries are what a rippled bed or a mesh obstacle needs. Each surface is a fixed collider (with
//! copies one period away in each periodic direction, so that a grain near a face meets what lies
//! across it); each moving grain is a ball. Collision groups keep grain–grain pairs out of
//! Rapier's broad phase (they stay on the fast path, `hertz_mindlin.rs`). The collision pipeline
//! runs on the current positions every step, and its contact-modification hook receives each
//! grain–surface manifold with fresh world-space points and distances: the hook takes the
//! touches and clears the solver contacts, so Rapier's own response never acts. The touches are
//! merged into contacts (`saltus_kernels::surface`), each keeping its tangential spring, and the
//! Hertz–Mindlin system computes their forces beside the grain pairs'.
//!
//! Rapier sees the scene in units of the smallest moving grain's diameter, as in `bridge.rs`.

use super::bridge::to_rapier;
use crate::components::{Moving, ParticleId, Position, Sphere};
use crate::contacts::Periodic;
use crate::stage_times::{StageTimes, start, stop};
use bevy_ecs::prelude::*;
use rapier3d_f64::math::Vector as GlamVec;
use rapier3d_f64::parry::utils::Array2;
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ActiveHooks, BroadPhaseBvh, ColliderBuilder, ColliderHandle, ColliderSet, CollisionPipeline,
    ContactModificationContext, Group, InteractionGroups, InteractionTestMode, IslandManager, NarrowPhase,
    PairFilterContext, PhysicsHooks, RigidBodySet, SolverFlags,
};
use saltus_kernels::math::Vec3;
use saltus_kernels::surface::{Geometry, Surface, SurfaceContact, SurfaceHit, carry_springs, distinct_contacts};
use std::sync::Mutex;

/// Collision groups: grains meet surfaces only, so Rapier's broad phase never pairs two grains.
const GRAIN: Group = Group::GROUP_1;
const SURFACE: Group = Group::GROUP_2;

/// How far beyond touching Rapier keeps manifold points, in its units (diameters): touches are
/// taken only where the grain is into the surface, so this only needs to be positive.
const PREDICTION: f64 = 0.05;

/// A point off a deeper contact's plane by less than this fraction of the grain's radius is on
/// it (see `saltus_kernels::surface::distinct_contacts`).
const PLANE_TOLERANCE: f64 = 1e-9;

/// What a collider stands for: a grain (its particle id) or a surface (its index in the case).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Owner {
    Grain(u32),
    Surface(u32),
}

impl Owner {
    fn encode(self) -> u128 {
        match self {
            Owner::Grain(i) => i as u128,
            Owner::Surface(s) => 1 << 64 | s as u128,
        }
    }

    fn decode(d: u128) -> Owner {
        if d >> 64 == 1 { Owner::Surface(d as u32) } else { Owner::Grain(d as u32) }
    }
}

/// The contact-modification hook: records every touch of a grain with a surface and leaves
/// Rapier nothing to solve.
#[derive(Default)]
struct TouchHook {
    /// Rapier length unit per metre [1/m].
    scale: f64,
    touches: Mutex<Vec<SurfaceHit>>,
}

impl PhysicsHooks for TouchHook {
    fn filter_contact_pair(&self, _: &PairFilterContext) -> Option<SolverFlags> {
        // Manifolds computed, no impulses: our law computes the force.
        Some(SolverFlags::empty())
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let owner = |h: ColliderHandle| Owner::decode(context.colliders[h].user_data);
        let (grain, surface, grain_first) = match (owner(context.collider1), owner(context.collider2)) {
            (Owner::Grain(g), Owner::Surface(s)) => (g, s, true),
            (Owner::Surface(s), Owner::Grain(g)) => (g, s, false),
            _ => return,
        };
        let Some(m) = context.rigid_mut() else { return };
        // The manifold's normal points out of collider 1.
        let n = *m.normal;
        let into_grain = if grain_first { -n } else { n };
        let mut touches = self.touches.lock().expect("no hook panicked");
        for sc in m.solver_contacts.iter() {
            if sc.dist >= 0.0 {
                continue;
            }
            let on_surface = if grain_first { sc.anchor2 } else { sc.anchor1 };
            touches.push(SurfaceHit {
                grain,
                surface,
                point: Vec3::new(on_surface.x, on_surface.y, on_surface.z) / self.scale,
                normal: Vec3::new(into_grain.x, into_grain.y, into_grain.z),
                overlap: -sc.dist / self.scale,
            });
        }
        m.solver_contacts.clear();
    }
}

/// What the Hertz–Mindlin law needs of one surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceModel {
    /// Effective moduli (E*, G*) [Pa] of a grain against this surface.
    pub moduli: (f64, f64),
    /// Radius of curvature of the surface [m] where a grain touches it, for Hertz's effective
    /// radius: a ball's radius, infinite (flat) for every other shape.
    pub curvature_radius: f64,
}

/// Rapier's state for the surfaces and the contacts found on them this step.
#[derive(Resource)]
pub struct SurfaceScene {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    islands: IslandManager,
    pipeline: CollisionPipeline,
    hook: TouchHook,
    /// Each moving grain's ball, by particle id.
    balls: Vec<Option<ColliderHandle>>,
    /// Radius [m] by particle id.
    radii: Vec<f64>,
    pub models: Vec<SurfaceModel>,
    /// This step's contacts, sorted by grain then surface; their springs advance in place.
    pub contacts: Vec<SurfaceContact>,
    previous: Vec<SurfaceContact>,
    hits: Vec<SurfaceHit>,
}

impl SurfaceScene {
    /// The scene of `surfaces` (with their `models`) for the moving `grains` (id, centre [m],
    /// diameter [m]).
    pub fn new(
        surfaces: &[Surface],
        models: Vec<SurfaceModel>,
        grains: &[(u32, Vec3, f64)],
        periodic: &Periodic,
    ) -> Self {
        let d_min = grains.iter().map(|g| g.2).fold(f64::INFINITY, f64::min);
        let scale = if d_min.is_finite() { 1.0 / d_min } else { 1.0 };
        let mut colliders = ColliderSet::new();
        let offsets = periodic_offsets(periodic);
        for (k, s) in surfaces.iter().enumerate() {
            for off in &offsets {
                let c = surface_collider(s, *off, scale)
                    .collision_groups(InteractionGroups::new(SURFACE, GRAIN, InteractionTestMode::And))
                    .user_data(Owner::Surface(k as u32).encode());
                colliders.insert(hooked(c).build());
            }
        }
        let n = grains.iter().map(|g| g.0 as usize + 1).max().unwrap_or(0);
        let (mut balls, mut radii) = (vec![None; n], vec![0.0; n]);
        for &(id, x, d) in grains {
            let c = ColliderBuilder::ball(0.5 * d * scale)
                .translation(to_rapier(x, scale))
                .collision_groups(InteractionGroups::new(GRAIN, SURFACE, InteractionTestMode::And))
                .user_data(Owner::Grain(id).encode());
            balls[id as usize] = Some(colliders.insert(hooked(c).build()));
            radii[id as usize] = 0.5 * d;
        }
        SurfaceScene {
            bodies: RigidBodySet::new(),
            colliders,
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            islands: IslandManager::new(),
            pipeline: CollisionPipeline::new(),
            hook: TouchHook { scale, touches: Mutex::new(Vec::new()) },
            balls,
            radii,
            models,
            contacts: Vec::new(),
            previous: Vec::new(),
            hits: Vec::new(),
        }
    }

    /// Takes grain `id`'s ball into the detection or out of it: over MPI ranks only the rank
    /// that owns a grain finds its touches, so that each is found once.
    pub fn hold(&mut self, id: u32, held: bool) {
        if let Some(h) = self.balls.get(id as usize).copied().flatten() {
            self.colliders[h].set_enabled(held);
        }
    }

    /// Grain `id`'s contacts of the last detection, their springs as they stand (in the list's
    /// order).
    pub fn contacts_of(&self, id: u32) -> &[SurfaceContact] {
        &self.contacts[self.span_of(id)]
    }

    /// Where grain `id`'s contacts lie in the list (sorted by grain).
    fn span_of(&self, id: u32) -> std::ops::Range<usize> {
        self.contacts.partition_point(|c| c.hit.grain < id)..self.contacts.partition_point(|c| c.hit.grain <= id)
    }

    /// Makes `contacts` (all of grain `id`'s, in their order) its contacts here, in place of
    /// any held for it: a grain that changes rank brings its springs, which the next detection
    /// carries on.
    pub fn replace_contacts_of(&mut self, id: u32, contacts: Vec<SurfaceContact>) {
        debug_assert!(contacts.iter().all(|c| c.hit.grain == id), "contacts of grain {id} only");
        let span = self.span_of(id);
        self.contacts.splice(span, contacts);
    }

    /// Moves grain `id`'s ball to `x` [m].
    fn place(&mut self, id: u32, x: Vec3) {
        if let Some(h) = self.balls.get(id as usize).copied().flatten() {
            self.colliders[h].set_translation(to_rapier(x, self.hook.scale));
        }
    }

    /// Runs Rapier's detection on the current positions and turns its touches into this step's
    /// contacts, each with the spring of its match in the last step.
    fn detect(&mut self) {
        self.pipeline.step(
            PREDICTION,
            &mut self.islands,
            &mut self.broad,
            &mut self.narrow,
            &mut self.bodies,
            &mut self.colliders,
            &self.hook,
            &(),
        );
        std::mem::swap(&mut self.hits, &mut *self.hook.touches.lock().expect("no hook panicked"));
        // Sorted so that the contacts do not depend on the order Rapier visits its pairs in.
        let key = |h: &SurfaceHit| (h.grain, h.surface);
        self.hits.sort_by(|a, b| {
            key(a).cmp(&key(b)).then(b.overlap.total_cmp(&a.overlap)).then_with(|| {
                let p = |h: &SurfaceHit| [h.point.x, h.point.y, h.point.z];
                p(a).iter()
                    .zip(p(b).iter())
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
        });
        std::mem::swap(&mut self.previous, &mut self.contacts);
        self.contacts.clear();
        let mut i = 0;
        while i < self.hits.len() {
            let k = key(&self.hits[i]);
            let end = i + self.hits[i..].iter().take_while(|h| key(h) == k).count();
            let group = &self.hits[i..end];
            let tolerance = PLANE_TOLERANCE * self.radii[k.0 as usize];
            for j in distinct_contacts(group, tolerance) {
                self.contacts.push(SurfaceContact { hit: group[j], spring: Vec3::zeros(), damping: f64::NAN });
            }
            i = end;
        }
        carry_springs(&self.previous, &mut self.contacts);
        self.hits.clear();
    }
}

/// Surfaces and grains are standalone colliders (Rapier takes them for fixed); every pair of
/// them may collide, and the hooks see each pair.
fn hooked(c: ColliderBuilder) -> ColliderBuilder {
    c.active_collision_types(ActiveCollisionTypes::all())
        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS | ActiveHooks::MODIFY_SOLVER_CONTACTS)
}

/// Offsets [m] of a surface's copies: none, and one period either way in each periodic direction.
fn periodic_offsets(p: &Periodic) -> Vec<Vec3> {
    let shifts = |b: Option<(f64, f64)>| match b {
        Some((lo, hi)) => vec![0.0, hi - lo, lo - hi],
        None => vec![0.0],
    };
    let mut out = Vec::new();
    for dx in shifts(p.x) {
        for dy in shifts(p.y) {
            out.push(Vec3::new(dx, dy, 0.0));
        }
    }
    out
}

/// Rapier's collider for surface `s` moved by `offset` [m], in Rapier's units.
fn surface_collider(s: &Surface, offset: Vec3, scale: f64) -> ColliderBuilder {
    let t = saltus_kernels::math::vec3(s.translation) + offset;
    let rot = GlamVec::new(s.rotation[0], s.rotation[1], s.rotation[2]);
    match &s.geometry {
        Geometry::Heightfield { origin, spacing, heights } => {
            // Rapier's heightfield has its heights along local y, columns along local x and rows
            // along local z, centred on its origin; a quarter turn about x takes local y to z
            // and local z to -y, so the rows go in reverse (the file's first row is the smallest y).
            let (ny, nx) = (heights.len(), heights[0].len());
            let size = [spacing[0] * (nx - 1) as f64, spacing[1] * (ny - 1) as f64];
            let mut data = Vec::with_capacity(nx * ny);
            // Array2 is column-major: data[i + j nrows] is row i, column j.
            for col in 0..nx {
                for row in 0..ny {
                    data.push(heights[ny - 1 - row][col] * scale);
                }
            }
            let centre = Vec3::new(origin[0] + 0.5 * size[0], origin[1] + 0.5 * size[1], 0.0) + t;
            ColliderBuilder::heightfield(Array2::new(ny, nx, data), GlamVec::new(size[0] * scale, 1.0, size[1] * scale))
                .translation(to_rapier(centre, scale))
                .rotation(GlamVec::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0))
        }
        Geometry::Mesh { vertices, triangles } => {
            let v = vertices.iter().map(|p| GlamVec::new(p[0] * scale, p[1] * scale, p[2] * scale)).collect();
            ColliderBuilder::trimesh(v, triangles.clone())
                .expect("the mesh was checked on load")
                .translation(to_rapier(t, scale))
                .rotation(rot)
        }
        Geometry::Box { half_extents: h } => ColliderBuilder::cuboid(h[0] * scale, h[1] * scale, h[2] * scale)
            .translation(to_rapier(t, scale))
            .rotation(rot),
        Geometry::Ball { radius } => ColliderBuilder::ball(radius * scale).translation(to_rapier(t, scale)),
        Geometry::Cylinder { radius, half_height } => {
            // Rapier's cylinder lies along its local y; a quarter turn about x first puts it on z.
            let upright = rapier3d_f64::math::Rotation::from_scaled_axis(rot)
                * rapier3d_f64::math::Rotation::from_scaled_axis(GlamVec::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
            ColliderBuilder::cylinder(half_height * scale, radius * scale)
                .translation(to_rapier(t, scale))
                .rotation(upright.to_scaled_axis())
        }
    }
}

/// Moves the moving grains' balls and finds their contacts with the surfaces (over ranks, the
/// grains this rank owns).
pub fn detect_surface_contacts(
    mut scene: ResMut<SurfaceScene>,
    mut times: Option<ResMut<StageTimes>>,
    q: Query<(&ParticleId, &Position), (With<Sphere>, Moving)>,
) {
    let begun = start(&mut times);
    let scene = &mut *scene;
    for (id, x) in &q {
        scene.place(id.0, x.0);
    }
    scene.detect();
    stop(&mut times, begun, |t| &mut t.detect);
}
