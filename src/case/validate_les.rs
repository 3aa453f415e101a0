//! Checks of the `[fluid.les]` table: every value in range, the driving given once, the
//! smoothing kernel resolved by the grid, and a field to load matching the grid.

use super::checks::Checks;
use super::les::{ClosureKind, LesSpec};
use super::schema::Case;
use crate::les::channel::{ADVECTIVE_LIMIT, DIFFUSIVE_LIMIT};

pub(super) fn les_checks(c: &mut Checks, case: &Case, les: &LesSpec) {
    let key = |k: &str| format!("fluid.les.{k}");
    for (d, &n) in les.cells.iter().enumerate() {
        let lo = if d == 2 { 2 } else { 1 };
        if !(lo..=1024).contains(&n) {
            c.fail(format!("fluid.les.cells[{d}]"), n, &format!("an integer in {lo}..=1024"));
        }
    }
    for (d, &l) in les.size.iter().enumerate() {
        c.positive(format!("fluid.les.size[{d}]"), l, "[m]");
    }
    c.within(key("stretch"), les.stretch, 0.0, 5.0, "(0 = uniform z faces)");
    match (les.friction_velocity, les.bulk_velocity) {
        (Some(u), None) => c.positive(key("friction_velocity"), u, "[m/s]"),
        (None, Some(u)) => c.positive(key("bulk_velocity"), u, "[m/s]"),
        (a, _) => c.fail(
            key("friction_velocity"),
            if a.is_some() { "given with bulk_velocity" } else { "missing" },
            "exactly one of friction_velocity [m/s] (constant pressure gradient) and bulk_velocity [m/s]",
        ),
    }
    if let Some(zp) = les.zero_plane {
        c.within(
            key("zero_plane"),
            zp,
            0.0,
            0.5 * les.size[2],
            "[m] (a bed's zero plane, in the lower half of the channel)",
        );
        if les.top != super::les::TopKind::FreeSlip {
            c.fail(key("zero_plane"), zp, "absent with top = \"no_slip\" (a bed under an open channel only)");
        }
    }
    if let Some(ks) = les.roughness {
        c.within(key("roughness"), ks, 0.0, 0.5 * les.size[2], "[m] (ks, in the lower half of the channel)");
    }
    if les.bed_is_wall() {
        match (les.zero_plane, les.roughness) {
            (Some(_), Some(ks)) if ks > 0.0 => {}
            (_, ks) => c.fail(
                key("bottom"),
                "\"rough_wall\"",
                &format!(
                    "given with fluid.les.zero_plane [m] (the floor) and fluid.les.roughness > 0 [m] (its ks){}",
                    ks.map_or(String::new(), |k| format!("; roughness is {k}"))
                ),
            ),
        }
    }
    if les.initial == super::les::InitialKind::RoughWall
        && (les.zero_plane.is_none() || les.roughness.is_none() || les.friction_velocity.is_none())
    {
        c.fail(
            key("initial"),
            "\"rough_wall\"",
            "given with fluid.les.zero_plane [m], fluid.les.roughness [m] and fluid.les.friction_velocity [m/s]",
        );
    }
    if let Some(k) = les.closure_constant {
        if les.closure == ClosureKind::None {
            c.fail(key("closure_constant"), k, "absent with closure = \"none\"");
        } else {
            c.within(key("closure_constant"), k, 1e-6, 1.0, "(C_s or C_w, dimensionless)");
        }
    }
    if !(les.cfl > 0.0 && les.cfl <= 1.0) {
        c.fail(
            key("cfl"),
            les.cfl,
            &format!(
                "0 < cfl <= 1, where 1 is the RK3 stability limit (advective {ADVECTIVE_LIMIT:.4}, diffusive {DIFFUSIVE_LIMIT})"
            ),
        );
    }
    if les.threads > 256 {
        c.fail(key("threads"), les.threads, "0 (every available core) to 256");
    }
    c.within(key("perturbation"), les.perturbation, 0.0, 1.0, "(relative to the bulk velocity)");
    c.non_negative(key("statistics_from"), les.statistics_from, "[s]");
    if let Some(t) = les.field_interval {
        c.positive(key("field_interval"), t, "[s] (simulated time between frames of the whole field)");
    }
    if let Some(z) = les.slice_height {
        c.within(key("slice_height"), z, 0.0, les.size[2], "[m] (within the channel height fluid.les.size[2])");
    }
    let sizes_ok = les.cells.iter().all(|&n| (1..=1024).contains(&n)) && les.size.iter().all(|&l| l > 0.0);
    if let (Some(w), true) = (les.kernel_width, sizes_ok) {
        let g = crate::les::Grid::channel(les.cells, les.size, les.stretch);
        let dz_max = (0..g.n[2]).map(|k| g.dz(k)).fold(0.0, f64::max);
        let need = 2.0 * g.dx.max(g.dy).max(dz_max);
        let most = 0.5 * les.size[0].min(les.size[1]);
        if !(w >= need && w <= most) {
            c.fail(
                key("kernel_width"),
                w,
                &format!(
                    "{need:.4e} <= width <= {most:.4e} [m]: at least two of the largest cells, at most half the box"
                ),
            );
        }
    }
    for (axis, bounds, length) in
        [("x", case.domain.periodic_x, les.size[0]), ("y", case.domain.periodic_y, les.size[1])]
    {
        if let Some([a, b]) = bounds {
            if a != 0.0 || (b - length).abs() > 1e-12 * length {
                c.fail(
                    format!("domain.periodic_{axis}"),
                    format!("[{a}, {b}]"),
                    &format!("[0, {length}]: the LES box (fluid.les.size)"),
                );
            }
        }
    }
    if let (Some(path), true) = (&les.load, sizes_ok) {
        match crate::les::restart::load(std::path::Path::new(path)) {
            Err(e) => c.fail(key("load"), path, &format!("a field saved by fluid.les.save ({e})")),
            Ok(snap) => {
                let g = crate::les::Grid::channel(les.cells, les.size, les.stretch);
                let same = snap.grid.n == g.n
                    && (snap.grid.dx - g.dx).abs() <= 1e-12 * g.dx
                    && (snap.grid.dy - g.dy).abs() <= 1e-12 * g.dy
                    && snap.grid.z_faces.iter().zip(&g.z_faces).all(|(a, b)| (a - b).abs() <= 1e-12 * les.size[2]);
                if !same {
                    c.fail(
                        key("load"),
                        path,
                        &format!(
                            "a field on this case's grid ({:?} cells, size {:?}, stretch {}); it holds {:?} cells",
                            les.cells, les.size, les.stretch, snap.grid.n
                        ),
                    );
                }
            }
        }
    }
}
