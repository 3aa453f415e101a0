//! The Rapier bridge: the one place where glam vectors (Rapier's math types) meet the project's
//! nalgebra vectors, and where Rapier's state lives.
//!
//! Rapier detects: its broad phase (a BVH of boxes with change detection) holds one box per grain
//! and periodic image, and reports a pair when two boxes come to overlap and again when they part.
//! Those events feed the [`PairList`]; the Hertz–Mindlin system then computes exact sphere
//! geometry and forces for each candidate. Rapier's narrow phase is not run: with every pair
//! refused to it by a contact hook (its manifolds would never be read), it still visited every
//! pair every step to ask the hook, which was a quarter of the step (see the contact
//! benchmark, docs/benchmarks/contacts.md); its solver and integrator are never used.
//!
//! Walls are not in the tree. A plane's box spans all space, so it would sit in every branch of
//! the tree and every moved box would be tested down to it (a quarter of a collapse's step went
//! there); and every grain is a candidate of every wall anyway. Each mobile grain is a
//! permanent candidate of each wall instead.
//!
//! Rapier sees the scene in units of the smallest grain diameter, and its own fattening of the
//! tree's leaves is set negligible (see [`RAPIER_SKIN_UNIT`]): the boxes we give it already carry
//! the detection margin.

use super::candidates::Candidates;
use super::pair_list::{Candidate, PairKey, PairList};
use super::periodic::Periodic;
use crate::components::{Fixed, ParticleId, Position, Sphere};
use crate::stage_times::{StageTimes, start, stop};
use bevy_ecs::prelude::*;
use rapier3d_f64::math::Vector as GlamVec;
use rapier3d_f64::prelude::{
    Aabb, ActiveCollisionTypes, BroadPhaseBvh, BroadPhasePairEvent, ColliderBuilder, ColliderHandle, ColliderSet,
    IntegrationParameters, RigidBodySet,
};
use saltus_kernels::math::Vec3;

/// A position [m] in Rapier's units (`scale` = 1 / smallest diameter [1/m]).
pub(super) fn to_rapier(v: Vec3, scale: f64) -> GlamVec {
    GlamVec::new(v.x * scale, v.y * scale, v.z * scale)
}

/// What a collider stands for, packed into Rapier's `user_data`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tag {
    /// Particle id.
    pub index: u32,
    /// 0 for the grain itself, 1..=3 for a periodic image.
    pub image: u8,
    pub fixed: bool,
}

impl Tag {
    fn encode(self) -> u128 {
        self.index as u128 | (self.image as u128) << 32 | (self.fixed as u128) << 41
    }

    pub fn decode(d: u128) -> Tag {
        Tag { index: d as u32, image: (d >> 32) as u8, fixed: (d >> 41) & 1 == 1 }
    }
}

/// The candidate a pair of colliders stands for, if it can be a DEM contact: not two images, not
/// two fixed grains, not a grain with its own image.
pub fn candidate_of(a: Tag, b: Tag) -> Option<PairKey> {
    let accepted = !(a.fixed && b.fixed) && (a.image == 0 || b.image == 0) && a.index != b.index;
    accepted.then(|| PairKey::grains(a.index, b.index))
}

/// Rapier's detection state: one collider per grain and per periodic image.
#[derive(Resource)]
pub struct RapierScene {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    broad: BroadPhaseBvh,
    params: IntegrationParameters,
    events: Vec<BroadPhasePairEvent>,
    /// Candidate pairs from the broad phase's events.
    pub pairs: PairList,
    /// Collider handles per particle id: the grain, then its images.
    handles: Vec<Vec<ColliderHandle>>,
    /// Distance from a periodic face within which a grain's images are live [m].
    image_reach: f64,
    /// Rapier length unit per metre: 1 / smallest diameter [1/m].
    scale: f64,
    /// Where each grain was when its boxes last moved [m].
    synced: Vec<Vec3>,
    /// How far a grain may move before its boxes follow [m].
    lag: f64,
    /// Tags by collider index: a compact copy of `user_data`.
    tags: Vec<Tag>,
    /// Half-width of each grain's box [Rapier's units]: radius plus half the margin.
    half_width: Vec<f64>,
    /// Whether each collider's box is parked (an image away from the faces), by collider index.
    parked: Vec<bool>,
}

impl RapierScene {
    /// Colliders for `grains` (id, centre [m], diameter [m], fixed), and a candidate of each wall
    /// (of `wall_count`) for each mobile grain; boxes reach half of `skin` (a fraction of the
    /// smallest diameter) beyond their spheres.
    pub fn new(grains: &[(u32, Vec3, f64, bool)], wall_count: usize, periodic: &Periodic, skin: f64) -> Self {
        let mut colliders = ColliderSet::new();
        let mut handles = vec![Vec::new(); grains.len()];
        let d_min = grains.iter().map(|g| g.2).fold(f64::MAX, f64::min);
        let d_max = grains.iter().map(|g| g.2).fold(0.0, f64::max);
        let scale = 1.0 / d_min;
        let prediction = skin * d_min;
        let lag = LAG_FRACTION * prediction;
        // An image can touch a grain across the face only if its own grain lies within one
        // largest diameter (plus the margin and both lags) of that face.
        let image_reach = d_max + 2.0 * prediction + 2.0 * lag;
        for &(id, _, d, fixed) in grains {
            let images = std::iter::once(0).chain(periodic.images().iter().copied());
            handles[id as usize] = images
                .map(|image| {
                    let tag = Tag { index: id, image, fixed };
                    colliders.insert(detectable(ColliderBuilder::ball(0.5 * d * scale)).user_data(tag.encode()).build())
                })
                .collect();
        }
        let mut tags = vec![Tag { index: u32::MAX, image: 0, fixed: true }; colliders.len() + 1];
        for (h, c) in colliders.iter() {
            let i = h.into_raw_parts().0 as usize;
            if i >= tags.len() {
                tags.resize(i + 1, tags[0]);
            }
            tags[i] = Tag::decode(c.user_data);
        }
        let mut scene = RapierScene {
            bodies: RigidBodySet::new(),
            colliders,
            broad: BroadPhaseBvh::new(),
            params: IntegrationParameters { length_unit: RAPIER_SKIN_UNIT, ..Default::default() },
            events: Vec::new(),
            pairs: PairList::default(),
            handles,
            image_reach,
            scale,
            synced: grains.iter().map(|g| g.1).collect(),
            lag,
            parked: vec![false; tags.len()],
            tags,
            half_width: grains.iter().map(|g| 0.5 * (g.2 + prediction) * scale).collect(),
        };
        for &(id, x, _, fixed) in grains {
            scene.place(id as usize, x, periodic);
            if !fixed {
                for wall in 0..wall_count as u32 {
                    scene.pairs.add(PairKey::Wall { grain: id, wall });
                }
            }
        }
        scene.detect();
        scene
    }

    /// The tag of a collider.
    pub fn tag(&self, h: ColliderHandle) -> Tag {
        self.tags[h.into_raw_parts().0 as usize]
    }

    /// Moves grain `i`'s boxes (and its live images' boxes) to a grain at `x`.
    fn place(&mut self, i: usize, x: Vec3, periodic: &Periodic) {
        self.synced[i] = x;
        for slot in 0..self.handles[i].len() {
            let h = self.handles[i][slot];
            let image = periodic_image(periodic, slot);
            // Images far from a face could touch nothing and would only crowd the broad phase
            // (each other, mostly): their boxes are parked, each at a spot of its own far below
            // the scene, where they overlap nothing. Parking, unlike removing a box, lets Rapier
            // report the parked box's pairs as gone and keeps its tree from a full refit.
            let live = image == 0 || image_live(periodic, x, image, self.image_reach);
            let parked = &mut self.parked[h.into_raw_parts().0 as usize];
            if !live && *parked {
                continue;
            }
            *parked = !live;
            let centre = if live {
                to_rapier(x + periodic.image_offset(x, image), self.scale)
            } else {
                GlamVec::new(0.0, 0.0, PARKING_DEPTH - 4.0 * h.into_raw_parts().0 as f64)
            };
            let r = self.half_width[i];
            self.broad.set_aabb(&self.params, h, Aabb::new(centre - GlamVec::splat(r), centre + GlamVec::splat(r)));
        }
    }

    /// Runs the broad phase over the boxes moved since the last call and applies its pair
    /// events to the candidate list.
    fn detect(&mut self) {
        self.events.clear();
        self.broad.update(&self.params, &self.colliders, &self.bodies, &[], &[], &mut self.events);
        for e in &self.events {
            let (pair, added) = match e {
                BroadPhasePairEvent::AddPair(p) => (p, true),
                BroadPhasePairEvent::DeletePair(p) => (p, false),
            };
            let Some(key) = candidate_of(self.tag(pair.collider1), self.tag(pair.collider2)) else { continue };
            if added {
                self.pairs.add(key);
            } else {
                self.pairs.remove(key);
            }
        }
        self.pairs.tidy();
    }
}

impl Candidates for RapierScene {
    fn candidates(&self) -> &[Candidate] {
        self.pairs.as_slice()
    }

    fn candidates_mut(&mut self) -> &mut [Candidate] {
        self.pairs.as_mut_slice()
    }

    fn is_candidate(&self, key: PairKey) -> bool {
        self.pairs.contains(key)
    }

    fn grain_count(&self) -> usize {
        self.handles.len()
    }
}

/// Rapier pairs only colliders whose body types may collide; ours have no bodies (Rapier takes
/// them for fixed), and fixed-fixed pairs are off by default.
fn detectable(c: ColliderBuilder) -> ColliderBuilder {
    c.active_collision_types(ActiveCollisionTypes::all())
}

/// Moves the boxes of every mobile grain that strayed from where Rapier last saw it.
pub fn sync_colliders(
    mut scene: ResMut<RapierScene>,
    periodic: Res<Periodic>,
    mut times: Option<ResMut<StageTimes>>,
    q: Query<(&ParticleId, &Position), (With<Sphere>, Without<Fixed>)>,
) {
    let begun = start(&mut times);
    let scene = &mut *scene;
    for (id, x) in &q {
        let i = id.0 as usize;
        // Lazy sync: a box moves only once its grain has strayed `lag` from where Rapier last
        // saw it (or crossed the box middle, which flips its images). Exactness is untouched:
        // forces use the true positions, and Rapier finds every pair within
        // `prediction - 2 lag` of touching.
        let last = scene.synced[i];
        let flipped = periodic.image_offset(x.0, 3) != periodic.image_offset(last, 3);
        if (x.0 - last).norm_squared() <= scene.lag * scene.lag && !flipped {
            continue;
        }
        scene.place(i, x.0, &periodic);
    }
    stop(&mut times, begun, |t| &mut t.sync);
}

/// Lag of the lazy sync as a fraction of the detection margin (`contacts.skin`): two lagging grains close the gap
/// Rapier sees by at most twice this, which must stay below the margin (touching grains are then
/// always candidates: their boxes, where Rapier saw them, are less than a margin apart).
const LAG_FRACTION: f64 = 0.45;

/// Rapier's length unit in its units (diameters): it fattens every tree leaf by 4 % of it. Our
/// lazy sync already holds each box until its grain has moved a lag, so Rapier's own fattening
/// is made negligible (4e-4 D) and the candidates are the pairs of our boxes.
const RAPIER_SKIN_UNIT: f64 = 0.01;

/// Height (in Rapier's units) below which parked image boxes sit, far from any scene.
const PARKING_DEPTH: f64 = -1.0e7;

/// Whether image `image` of a grain at `x` can reach a grain on the other side of its faces.
fn image_live(p: &Periodic, x: Vec3, image: u8, reach: f64) -> bool {
    let near = |b: Option<(f64, f64)>, c: f64| b.is_some_and(|(lo, hi)| c - lo < reach || hi - c < reach);
    (image & 1 == 0 || near(p.x, x.x)) && (image & 2 == 0 || near(p.y, x.y))
}

fn periodic_image(p: &Periodic, slot: usize) -> u8 {
    if slot == 0 { 0 } else { p.images()[slot - 1] }
}

/// Runs Rapier's broad phase on the moved boxes and updates the candidate pairs.
pub fn detect_contacts(mut scene: ResMut<RapierScene>, mut times: Option<ResMut<StageTimes>>) {
    let begun = start(&mut times);
    scene.detect();
    stop(&mut times, begun, |t| &mut t.detect);
}
