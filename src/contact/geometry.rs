//! Where two spheres, or a sphere and a plane, touch, and how their surfaces move there: the
//! [`ContactState`] the law takes. The contact point lies half the overlap inside each surface.

use super::lanes::{Lane, V3};
use super::{ContactLanes, ContactState};
use crate::math::Vec3;

/// Contact of sphere i (radius `ri` [m], velocity `ui` [m/s], spin `wi` [rad/s]) with sphere j,
/// `d` [m] the vector from i's centre to j's (its nearest periodic image), `dist` = |d| [m],
/// touching (`dist < ri + rj`).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn sphere_sphere(d: Vec3, dist: f64, ri: f64, ui: Vec3, wi: Vec3, rj: f64, uj: Vec3, wj: Vec3) -> ContactState {
    sphere_sphere_lanes(d.into(), dist, ri, ui.into(), wi.into(), rj, uj.into(), wj.into()).into()
}

/// [`sphere_sphere`] of one pair or of a batch side by side (see [`Lane`]): the one function
/// that holds the geometry.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn sphere_sphere_lanes<T: Lane>(
    d: V3<T>,
    dist: T,
    ri: T,
    ui: V3<T>,
    wi: V3<T>,
    rj: T,
    uj: V3<T>,
    wj: V3<T>,
) -> ContactLanes<T> {
    let overlap = ri + rj - dist;
    // One division for the three components.
    let normal = d.scale(T::splat(1.0) / dist);
    let half = T::splat(0.5);
    let (arm_i, arm_j) = (ri - half * overlap, rj - half * overlap);
    let vi = ui + wi.cross(&normal.scale(arm_i));
    let vj = uj + wj.cross(&(-normal).scale(arm_j));
    ContactLanes { normal, overlap, arm_i, arm_j, relative_velocity: vj - vi, relative_spin: wi - wj }
}

/// Contact of a sphere (radius `r` [m], velocity `u` [m/s], spin `w` [rad/s]) with a resting
/// plane of unit normal `wall_normal` (into the domain), the sphere `overlap` [m] > 0 into it.
#[inline]
pub fn sphere_wall(overlap: f64, wall_normal: Vec3, r: f64, u: Vec3, w: Vec3) -> ContactState {
    let normal = -wall_normal;
    let arm_i = r - 0.5 * overlap;
    ContactState {
        normal,
        overlap,
        arm_i,
        arm_j: 0.0,
        relative_velocity: -(u + w.cross(&(normal * arm_i))),
        relative_spin: w,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheres_moving_as_one_rigid_body_have_no_relative_motion_at_the_contact() {
        // Two spheres overlapping by 1e-6 m, the pair turning rigidly at w about z around the
        // origin (sphere i's centre): each centre moves at w x r_centre and spins at w.
        let (ri, rj, w) = (1e-3, 2e-3, Vec3::new(0.0, 0.0, 7.0));
        let dist = ri + rj - 1e-6;
        let d = Vec3::new(0.6, 0.8, 0.0) * dist;
        let c = sphere_sphere(d, dist, ri, Vec3::zeros(), w, rj, w.cross(&d), w);
        assert!((c.overlap - 1e-6).abs() < 1e-18);
        assert!((c.arm_i + c.arm_j - dist).abs() < 1e-18, "the arms meet at one point");
        assert!(c.relative_velocity.norm() < 1e-15, "{:?}", c.relative_velocity);
        assert_eq!(c.relative_spin, Vec3::zeros());
    }

    #[test]
    fn a_spinning_sphere_slides_its_surface_over_a_resting_one_at_spin_times_arm() {
        let (r, w) = (1e-3, 40.0);
        let dist = 2.0 * r - 2e-6;
        let c = sphere_sphere(Vec3::x() * dist, dist, r, Vec3::zeros(), Vec3::y() * w, r, Vec3::zeros(), Vec3::zeros());
        // i's surface point at +x moves at w y x (arm x) = -w arm z; j's is still.
        let want = Vec3::z() * (w * (r - 1e-6));
        assert!((c.relative_velocity - want).norm() < 1e-15, "{:?}", c.relative_velocity);
    }

    #[test]
    fn a_sphere_approaching_a_floor_has_the_floor_approach_it() {
        let c = sphere_wall(2e-7, Vec3::z(), 5e-4, Vec3::new(0.1, 0.0, -0.3), Vec3::zeros());
        assert_eq!(c.normal, -Vec3::z());
        // Seen from the sphere, the floor moves toward it: approach speed -v_rel . n = 0.3.
        assert!((-c.relative_velocity.dot(&c.normal) - 0.3).abs() < 1e-15);
        assert!((c.arm_i - (5e-4 - 1e-7)).abs() < 1e-18);
    }
}
