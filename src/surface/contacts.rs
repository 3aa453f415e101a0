//! From the touches a narrow phase reports (one per triangle of a mesh or heightfield near a
//! grain) to the contacts a grain has with a surface, each with its tangential spring.
//!
//! A sphere near an edge shared by two triangles of a flat or convex surface is reported by both:
//! by the one under its centre at the foot of the perpendicular, and by the other at the nearest
//! point of its edge, a little less deep. Only the first is a contact; counting both would double
//! the force as the grain crosses the edge. In a concave corner, though, a sphere can touch two
//! faces at once. The rule that tells them apart: taking the touches deepest first, a touch is a
//! contact of its own only if its point lies off the tangent plane of every deeper contact, on
//! the grain's side (its point above that plane). An edge or vertex point of a neighbouring
//! triangle on a flat or convex surface lies on or below it; the second face of a concave corner
//! rises above it. The deepest touch is the nearest point of the surface to the centre, so the
//! kept force is continuous as the grain crosses edges and vertices.

use crate::math::Vec3;

/// One touch of a grain with a surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceHit {
    /// Particle id.
    pub grain: u32,
    /// Index of the surface in the case.
    pub surface: u32,
    /// The touched point of the surface [m].
    pub point: Vec3,
    /// Unit normal from the surface into the grain.
    pub normal: Vec3,
    /// Depth of the grain into the surface [m] (> 0).
    pub overlap: f64,
}

/// A contact of a grain with a surface, with what it carries from step to step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceContact {
    pub hit: SurfaceHit,
    /// Tangential spring [m] (supplement eq. 23).
    pub spring: Vec3,
    /// The contact's own damping ratio in a liquid, set at first touch; NaN until then.
    pub damping: f64,
}

/// A contact carries the spring of the last step's contact of the same grain and surface whose
/// normal is closest to its own, if their normals are within 60 degrees: a normal turns by far
/// less in one step, and two contacts of one grain in a concave corner are farther apart.
pub const SPRING_MATCH_COS: f64 = 0.5;

/// Indices of the distinct contacts among `hits`, all of one grain on one surface, in order of
/// depth (see the module's rule); `tolerance` [m] is how far above a deeper contact's plane a
/// point must lie to count as off it.
pub fn distinct_contacts(hits: &[SurfaceHit], tolerance: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..hits.len()).collect();
    order.sort_by(|&a, &b| hits[b].overlap.total_cmp(&hits[a].overlap).then(a.cmp(&b)));
    let mut kept: Vec<usize> = Vec::with_capacity(1);
    for j in order {
        let h = &hits[j];
        if kept.iter().all(|&k| (h.point - hits[k].point).dot(&hits[k].normal) > tolerance) {
            kept.push(j);
        }
    }
    kept
}

/// Gives each contact of `current` the spring and damping of its match in `previous` (see
/// [`SPRING_MATCH_COS`]); both are sorted by grain, then surface. A contact without a match
/// starts with no spring and its damping unset; a previous contact matches at most one.
pub fn carry_springs(previous: &[SurfaceContact], current: &mut [SurfaceContact]) {
    let key = |c: &SurfaceContact| (c.hit.grain, c.hit.surface);
    let mut taken = vec![false; previous.len()];
    let mut start = 0;
    let mut i = 0;
    while i < current.len() {
        let k = key(&current[i]);
        let mut end = i;
        while end < current.len() && key(&current[end]) == k {
            end += 1;
        }
        while start < previous.len() && key(&previous[start]) < k {
            start += 1;
        }
        let mut stop = start;
        while stop < previous.len() && key(&previous[stop]) == k {
            stop += 1;
        }
        for c in &mut current[i..end] {
            let best = (start..stop)
                .filter(|&p| !taken[p])
                .map(|p| (p, previous[p].hit.normal.dot(&c.hit.normal)))
                .filter(|&(_, cos)| cos > SPRING_MATCH_COS)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((p, _)) => {
                    taken[p] = true;
                    c.spring = previous[p].spring;
                    c.damping = previous[p].damping;
                }
                None => {
                    c.spring = Vec3::zeros();
                    c.damping = f64::NAN;
                }
            }
        }
        i = end;
    }
}

crate::persist_fields!(SurfaceHit { grain, surface, point, normal, overlap });
crate::persist_fields!(SurfaceContact { hit, spring, damping });

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(point: Vec3, normal: Vec3, overlap: f64) -> SurfaceHit {
        SurfaceHit { grain: 0, surface: 0, point, normal: normal.normalize(), overlap }
    }

    #[test]
    fn an_edge_point_of_a_flat_neighbour_is_not_a_second_contact() {
        // Centre at (0.2, 0, r - 1e-6) over a flat floor; triangle A's face holds the foot of
        // the perpendicular, triangle B's nearest point is on their shared edge x = 0.
        let r = 1e-3;
        let c = Vec3::new(0.2e-3, 0.0, r - 1e-6);
        let face = hit(Vec3::new(c.x, 0.0, 0.0), Vec3::z(), 1e-6);
        let edge_point = Vec3::new(0.0, 0.0, 0.0);
        let edge = hit(edge_point, c - edge_point, r - c.norm());
        assert_eq!(distinct_contacts(&[edge, face], 1e-12), vec![1]);
        // The same point reported twice (a shared vertex) is one contact.
        assert_eq!(distinct_contacts(&[face, face], 1e-12), vec![0]);
    }

    #[test]
    fn both_faces_of_a_concave_corner_are_contacts_and_a_convex_ridge_gives_one() {
        // A valley: floor z = 0 and a wall x = 0, a sphere of radius r pressed into both.
        let r = 1e-3;
        let c = Vec3::new(r - 2e-6, 0.0, r - 1e-6);
        let floor = hit(Vec3::new(c.x, 0.0, 0.0), Vec3::z(), 1e-6);
        let wall = hit(Vec3::new(0.0, 0.0, c.z), Vec3::x(), 2e-6);
        assert_eq!(distinct_contacts(&[floor, wall], 1e-12), vec![1, 0]);
        // A ridge along y at the origin, faces sloping down at 10 degrees either side; the
        // centre a little to the right of the ridge: the right face's foot is the contact, the
        // left face's nearest point (the ridge line) lies in the right face's plane.
        let s = 10f64.to_radians();
        let n_right = Vec3::new(s.sin(), 0.0, s.cos());
        let foot = Vec3::new(s.cos(), 0.0, -s.sin()) * 1e-5;
        let c = foot + n_right * (r - 1e-6);
        let right = hit(foot, n_right, 1e-6);
        let ridge = hit(Vec3::zeros(), c, r - c.norm());
        assert_eq!(distinct_contacts(&[ridge, right], 1e-12), vec![1]);
    }

    #[test]
    fn springs_follow_the_contact_with_the_nearest_normal_and_a_new_one_starts_fresh() {
        let mk = |grain, n: Vec3, spring| SurfaceContact {
            hit: SurfaceHit { grain, surface: 0, point: Vec3::zeros(), normal: n.normalize(), overlap: 1e-7 },
            spring,
            damping: 0.3,
        };
        let previous = [mk(1, Vec3::z(), Vec3::x()), mk(1, Vec3::x(), Vec3::y()), mk(2, Vec3::z(), Vec3::y())];
        let mut current = [
            mk(1, Vec3::new(0.99, 0.0, 0.1), Vec3::zeros()),
            mk(1, Vec3::new(0.1, 0.0, 0.99), Vec3::zeros()),
            mk(3, Vec3::z(), Vec3::zeros()),
        ];
        carry_springs(&previous, &mut current);
        assert_eq!(current[0].spring, Vec3::y(), "the wall's spring");
        assert_eq!(current[1].spring, Vec3::x(), "the floor's spring");
        assert_eq!(current[2].spring, Vec3::zeros());
        assert!(current[2].damping.is_nan());
        // A normal turned past 60 degrees is a different contact.
        let mut turned = [mk(2, Vec3::new(1.0, 0.0, 0.3), Vec3::zeros())];
        carry_springs(&previous, &mut turned);
        assert_eq!(turned[0].spring, Vec3::zeros());
    }
}
