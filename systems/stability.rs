//! The watchdog at the end of every step: the run stops at the first moving grain whose state
//! is no longer finite or that has left the domain, naming it, the step, the quantity and the
//! likely cause. (Deep overlaps are caught where they are computed, in the contact law; the
//! flow's Courant number and finiteness in the LES step.)

use super::components::{Moving, ParticleId, Position, Sphere, Spin, Velocity};
use super::contacts::ContactModel;
use super::les_flow::LesFlow;
use super::resources::{Clock, Fault, FaultKind};
use bevy_ecs::prelude::*;
use saltus_kernels::math::Vec3;

#[inline(always)]
fn finite(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// Whether [`grain_fault`] finds nothing wrong, decided with no square root and no message:
/// every grain passes at every step, so this is what the watchdog costs.
#[inline(always)]
pub fn grain_passes(x: Vec3, u: Vec3, w: Vec3, walls: &[(Vec3, Vec3)], depth: Option<(f64, f64)>) -> bool {
    motion_passes(x, u, walls, depth) && finite(&w)
}

/// The part of [`grain_passes`] that reads a grain's centre `x` [m] and velocity `u` [m/s], which
/// the integrator runs on the state it has just made, while it is still in registers.
#[inline(always)]
pub fn motion_passes(x: Vec3, u: Vec3, walls: &[(Vec3, Vec3)], depth: Option<(f64, f64)>) -> bool {
    walls.iter().all(|(point, normal)| (x - point).dot(normal) >= 0.0)
        && depth.is_none_or(|(bed, lid)| x.z >= bed && x.z <= lid)
        && finite(&u)
        && finite(&x)
}

/// The part of [`grain_passes`] that reads a grain's spin `w` [rad/s], run where spins are made.
#[inline(always)]
pub fn spin_passes(w: Vec3) -> bool {
    finite(&w)
}

/// What the watchdog's pass test needs, and whether some grain failed it this step. The
/// integrators test the state they make as they make it, so a step in which every grain passes
/// costs no pass of its own over the grains; [`check_finite`] looks for the grain that failed,
/// and the cause, only when one did.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct Watch {
    /// Each wall's point [m] and unit normal into the domain.
    pub walls: Vec<(Vec3, Vec3)>,
    /// The flow's bed and lid heights [m], when it has them.
    pub depth: Option<(f64, f64)>,
    /// Whether a grain failed [`motion_passes`] or [`spin_passes`] this step.
    pub tripped: bool,
}

impl Watch {
    /// The watch of a scene with contact `model` (its walls) and resolved flow `les` (its depth).
    pub fn of(model: Option<&ContactModel>, les: Option<&LesFlow>) -> Self {
        Watch {
            walls: model.map_or(Vec::new(), |m| m.walls.iter().map(|w| (w.point, w.normal)).collect()),
            // Under a rough-wall floor lies the bed it stands for, where loose grains rest and
            // roll at no flow; the contact walls hold them there.
            depth: les.map(|l| {
                let g = &l.flow.grid;
                let bed = if matches!(l.flow.walls.bottom, saltus_kernels::les::Wall::Rough { .. }) {
                    f64::NEG_INFINITY
                } else {
                    g.floor()
                };
                (bed, g.top())
            }),
            tripped: false,
        }
    }
}

/// Why a grain at `x` [m] moving at `u` [m/s] with spin `w` [rad/s] and radius `r` [m] cannot
/// go on, if it cannot: a state that is not finite, a centre behind a wall's plane (`walls`:
/// point [m] and unit normal into the domain), or outside the flow's depth `depth` (bed and
/// lid heights [m]). `dt` [s] is the step, for the cause.
pub fn grain_fault(
    x: Vec3,
    u: Vec3,
    w: Vec3,
    r: f64,
    dt: f64,
    walls: &[(Vec3, Vec3)],
    depth: Option<(f64, f64)>,
) -> Option<String> {
    if grain_passes(x, u, w, walls, depth) {
        return None;
    }
    if !finite(&u) {
        return Some(format!("velocity became {:?} m/s (reduce time.step)", u.as_slice()));
    }
    if !finite(&x) {
        return Some(format!("position became {:?} m (reduce time.step)", x.as_slice()));
    }
    if !finite(&w) {
        return Some(format!("spin became {:?} rad/s (reduce time.step)", w.as_slice()));
    }
    let travel = u.norm() * dt;
    let why = |what: String| {
        if travel > r {
            format!(
                "{what}: it moved {travel:.3e} m in its last step, more than its radius {r:.3e} m, at {:.3e} m/s (lower time.step)",
                u.norm()
            )
        } else {
            format!(
                "{what} at {:.3e} m/s, {travel:.3e} m per step against its radius {r:.3e} m: pushed through by a force the contact cannot hold (stiffen contacts.youngs_modulus or check the forces)",
                u.norm()
            )
        }
    };
    for (k, (point, normal)) in walls.iter().enumerate() {
        let d = (x - point).dot(normal);
        if d < 0.0 {
            return Some(why(format!(
                "left the domain through wall {k}: its centre is {:.3e} m behind the wall's plane",
                -d
            )));
        }
    }
    if let Some((bed, lid)) = depth.filter(|&(bed, lid)| x.z < bed || x.z > lid) {
        return Some(format!(
            "left the flow at z = {:.6e} m, outside its depth [{bed:.6e}, {lid:.6e}] m, moving at {:.3e} m/s: beyond the bed and the lid there is no flow to carry it (check its initial velocity and the lift, or deepen fluid.les.size)",
            x.z, u.z
        ));
    }
    None
}

/// Stops the run at the first moving grain that [`grain_fault`] names, once the integrators
/// have found that some grain fails (see [`Watch`]).
pub fn check_finite(
    clock: Res<Clock>,
    mut fault: ResMut<Fault>,
    mut watch: ResMut<Watch>,
    q: Query<(&ParticleId, &Position, &Velocity, &Spin, &Sphere), Moving>,
) {
    if !std::mem::take(&mut watch.tripped) {
        return;
    }
    let (walls, depth) = (&watch.walls, watch.depth);
    for (id, x, u, w, s) in &q {
        if let Some(cause) = grain_fault(x.0, u.0, w.0, 0.5 * s.diameter, clock.dt, walls, depth) {
            fault.raise(FaultKind::Unstable { particle: id.0, step: clock.step, time: clock.time, cause });
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grain_fault_names_each_trigger_and_passes_a_grain_inside() {
        let floor = [(Vec3::zeros(), Vec3::z())];
        let depth = Some((0.0, 1e-2));
        let (x, u, w, r, dt) = (Vec3::new(0.0, 0.0, 1e-3), Vec3::new(0.1, 0.0, 0.0), Vec3::zeros(), 2.5e-4, 1e-4);
        assert_eq!(grain_fault(x, u, w, r, dt, &floor, depth), None);
        let nan = Vec3::new(f64::NAN, 0.0, 0.0);
        assert!(grain_fault(x, nan, w, r, dt, &floor, depth).unwrap().starts_with("velocity"));
        assert!(grain_fault(nan, u, w, r, dt, &floor, depth).unwrap().starts_with("position"));
        let inf = Vec3::new(0.0, f64::INFINITY, 0.0);
        assert!(grain_fault(x, u, inf, r, dt, &floor, depth).unwrap().starts_with("spin"));
        // Fast through the floor: the step is the cause; slow: the force is.
        let below = Vec3::new(0.0, 0.0, -1e-5);
        let fast = grain_fault(below, Vec3::new(0.0, 0.0, -5.0), w, r, dt, &floor, depth).unwrap();
        assert!(
            fast.contains("wall 0") && fast.contains("more than its radius") && fast.contains("time.step"),
            "{fast}"
        );
        let slow = grain_fault(below, u, w, r, dt, &floor, depth).unwrap();
        assert!(slow.contains("wall 0") && slow.contains("youngs_modulus"), "{slow}");
        let above = Vec3::new(0.0, 0.0, 1.1e-2);
        assert!(grain_fault(above, u, w, r, dt, &[], depth).unwrap().contains("left the flow at z = 1.1"));
        assert_eq!(grain_fault(above, u, w, r, dt, &[], None), None, "no flow, no depth");
    }
}
