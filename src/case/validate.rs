//! Range checks on a parsed case. Each check names the key, the value and the allowed range.

use super::checks::Checks;
use super::error::Invalid;
use super::schema::{Case, FluidKind, FluidSpec};
use crate::forces::basset::BassetMethod;
use crate::integrate::crank_nicolson::ALPHA_STABLE_MIN;

fn fluid_kind_keys(c: &mut Checks, fluid: &FluidSpec) {
    let allowed = FluidSpec::keys_of(fluid.kind);
    for key in fluid.given_keys() {
        if !allowed.contains(&key) {
            let list = if allowed.is_empty() { "none".to_string() } else { allowed.join(", ") };
            c.fail(format!("fluid.{key}"), "given", &format!("absent: kind = {:?} takes {list}", fluid.kind));
        }
    }
    let need = |c: &mut Checks, key: &str, present: bool| {
        if !present {
            c.fail(format!("fluid.{key}"), "missing", &format!("required for kind = {:?}", fluid.kind));
        }
    };
    for (key, v) in [
        ("velocity", fluid.velocity),
        ("acceleration", fluid.acceleration),
        ("oscillation_amplitude", fluid.oscillation_amplitude),
    ] {
        if let Some(v) = v {
            c.finite_vec(format!("fluid.{key}"), v, "[m/s or m/s^2]");
        }
    }
    match fluid.kind {
        FluidKind::Vacuum | FluidKind::Quiescent => {}
        FluidKind::Les => need(c, "les", fluid.les.is_some()),
        FluidKind::Uniform => {
            need(c, "velocity", fluid.velocity.is_some());
            if let Some(f) = fluid.oscillation_frequency {
                c.non_negative("fluid.oscillation_frequency", f, "[Hz]");
            }
        }
        FluidKind::LinearShear => {
            need(c, "shear_rate", fluid.shear_rate.is_some());
            if let Some(s) = fluid.shear_rate {
                c.finite("fluid.shear_rate", s, "[1/s]");
            }
            if let Some(z) = fluid.reference_height {
                c.finite("fluid.reference_height", z, "[m]");
            }
        }
        FluidKind::LogLaw => {
            need(c, "friction_velocity", fluid.friction_velocity.is_some());
            if let Some(u) = fluid.friction_velocity {
                c.positive("fluid.friction_velocity", u, "[m/s]");
            }
            match (fluid.roughness_length, fluid.roughness_height) {
                (Some(_), Some(_)) => c.fail(
                    "fluid.roughness_length",
                    "given with fluid.roughness_height",
                    "exactly one of roughness_length (z0) [m] and roughness_height (ks) [m]",
                ),
                (None, None) => c.fail(
                    "fluid.roughness_length",
                    "missing",
                    "exactly one of roughness_length (z0) [m] and roughness_height (ks) [m]",
                ),
                (Some(z0), None) => c.positive("fluid.roughness_length", z0, "[m]"),
                (None, Some(ks)) => c.non_negative("fluid.roughness_height", ks, "[m] (0 for a smooth bed)"),
            }
            for (key, v) in [("bed_level", fluid.bed_level), ("displacement", fluid.displacement)] {
                if let Some(v) = v {
                    c.finite(format!("fluid.{key}"), v, "[m]");
                }
            }
            if let Some(h) = fluid.depth {
                c.positive("fluid.depth", h, "[m]");
            }
        }
    }
}

fn contacts_checks(c: &mut Checks, case: &Case) {
    for (i, w) in case.walls.iter().enumerate() {
        c.finite_vec(format!("walls[{i}].point"), w.point, "[m]");
        let n = w.normal;
        if !(n.iter().all(|v| v.is_finite()) && n.iter().map(|v| v * v).sum::<f64>() > 0.0) {
            c.fail(format!("walls[{i}].normal"), format!("{n:?}"), "a finite non-zero vector");
        }
        c.material(&format!("walls[{i}]"), w.youngs_modulus, w.poisson_ratio);
    }
    let grains = case.grains();
    let d_max = grains.iter().map(|g| g.diameter).fold(0.0, f64::max);
    for (key, b) in [("domain.periodic_x", case.domain.periodic_x), ("domain.periodic_y", case.domain.periodic_y)] {
        if let Some([lo, hi]) = b {
            if !(lo.is_finite() && hi.is_finite() && hi - lo > 2.0 * d_max) {
                c.fail(
                    key,
                    format!("[{lo}, {hi}]"),
                    &format!("finite bounds more than 2 grain diameters ({:e} m) apart", 2.0 * d_max),
                );
            }
        }
    }
    let Some(k) = &case.contacts else {
        if !case.walls.is_empty() {
            c.fail("walls", "given without [contacts]", "walls act only through contacts: add a [contacts] table");
        }
        return;
    };
    c.positive("contacts.youngs_modulus", k.youngs_modulus, "[Pa]");
    c.within("contacts.poisson_ratio", k.poisson_ratio, -1.0, 0.5, "");
    if let Err(p) =
        crate::contact::ContactLaw::from_coefficients(k.restitution, k.friction, k.rolling_friction, k.normal_floor)
    {
        c.fail(p.key, p.value, p.allowed);
    }
    if k.threads > 256 {
        c.fail("contacts.threads", k.threads, "0 (every available core) to 256");
    }
    // Below a hundredth the detector works at nearly every step; above one diameter each grain
    // lists more than its neighbours' neighbours. Neither is wrong, both only slow.
    c.within("contacts.skin", k.skin, 0.01, 1.0, "(fraction of the smallest diameter)");
    c.within("contacts.max_step_fraction_of_rayleigh", k.max_step_fraction_of_rayleigh, 1e-6, 1.0, "");
    if k.restitution_model == crate::contact::RestitutionModel::Stokes && case.fluid.kind == FluidKind::Vacuum {
        c.fail(
            "contacts.restitution_model",
            "\"stokes\"",
            "\"constant\" in vacuum: the Stokes number needs a liquid's viscosity ([fluid])",
        );
    }
    // The DEM step against the Rayleigh time of the smallest, lightest grain.
    let mat = crate::contact::ElasticMaterial { youngs_modulus: k.youngs_modulus, poisson_ratio: k.poisson_ratio };
    let t_r = grains
        .iter()
        .map(|g| crate::contact::rayleigh_time(0.5 * g.diameter, g.density, &mat))
        .fold(f64::INFINITY, f64::min);
    let dt = case.dem_step();
    let limit = k.max_step_fraction_of_rayleigh * t_r;
    if t_r.is_finite() && dt > limit && !k.allow_large_step && c.is_empty() {
        c.fail(
            "time.step",
            format!("{} (DEM step {dt:.4e} s with time.dem_substeps = {})", case.time.step, case.time.dem_substeps),
            &format!(
                "a DEM step <= {limit:.4e} s = contacts.max_step_fraction_of_rayleigh ({}) x Rayleigh time {t_r:.4e} s; lower time.step, raise time.dem_substeps, soften contacts.youngs_modulus, or set contacts.allow_large_step = true",
                k.max_step_fraction_of_rayleigh
            ),
        );
    }
    damping_resolution_check(c, case, k, &mat, &grains, dt);
}

/// A dry restitution whose dashpots the step cannot carry would be cut to what it can (see
/// `contact/stable_damping.rs`) and rebound livelier than asked: refused, naming the step that
/// resolves them, for a head-on impact of each grain at 1 m/s (or the fastest initial speed) on
/// a wall (or an equal grain, without walls). Film-damped contacts in a liquid (the Stokes
/// model) barely rebound either way and are left to the limiter.
fn damping_resolution_check(
    c: &mut Checks,
    case: &Case,
    k: &crate::case::ContactsSpec,
    mat: &crate::contact::ElasticMaterial,
    grains: &[crate::case::GrainSpec],
    dt: f64,
) {
    use crate::contact::{RESOLVED_DASHPOT_RATE, effective_shear, effective_youngs, impact_rate_step};
    if k.restitution_model != crate::contact::RestitutionModel::Constant
        || !(k.restitution > 0.0 && k.restitution < 1.0)
        || k.allow_large_step
        || !c.is_empty()
    {
        return;
    }
    let beta = crate::contact::Damping { restitution: k.restitution }.beta();
    let speed = grains.iter().map(|g| crate::math::vec3(g.velocity).norm()).fold(1.0, f64::max);
    let wall = !case.walls.is_empty();
    let worst = grains
        .iter()
        .filter(|g| !g.fixed)
        .map(|g| {
            let (r, m) = (0.5 * g.diameter, g.density * crate::math::sphere_volume(g.diameter));
            let (e, s, pr, pm) = if wall {
                (effective_youngs(mat, None), effective_shear(mat, None), r, m)
            } else {
                (effective_youngs(mat, Some(mat)), effective_shear(mat, Some(mat)), 0.5 * r, 0.5 * m)
            };
            impact_rate_step(beta, e, s, pr, pm, r, m, k.friction > 0.0, speed, dt)
        })
        .fold(0.0, f64::max);
    if worst > RESOLVED_DASHPOT_RATE {
        c.fail(
            "contacts.restitution",
            k.restitution,
            &format!(
                "a damping the DEM step {dt:.4e} s resolves: a {speed} m/s impact on {} needs its dashpots' summed rate x step ({worst:.2}) <= {RESOLVED_DASHPOT_RATE}, so a DEM step <= {:.4e} s; lower time.step, raise time.dem_substeps, raise contacts.restitution, or set contacts.allow_large_step = true (the damping is then cut to what the step carries and rebounds are livelier than e)",
                if wall { "a wall" } else { "an equal grain" },
                dt * RESOLVED_DASHPOT_RATE / worst
            ),
        );
    }
}

fn statistics_checks(c: &mut Checks, case: &Case) {
    let Some(s) = &case.statistics else { return };
    c.non_negative("statistics.start", s.start, "[s]");
    if s.start.is_finite() && s.start >= case.time.end {
        c.fail("statistics.start", s.start, &format!("before time.end = {} s", case.time.end));
    }
    c.finite("statistics.rest_level", s.rest_level, "[m]");
    c.finite("statistics.bed_top", s.bed_top, "[m]");
    c.within("statistics.lift_off", s.lift_off, 0.0, 10.0, "(grain diameters)");
    c.within("statistics.theta_c_comparison", s.theta_c_comparison, 1e-3, 1.0, "");
    c.positive("statistics.batch", s.batch, "[s]");
    if let Some(v) = s.moving_speed {
        c.positive("statistics.moving_speed", v, "[m/s] (a loose grain faster than this is moving)");
    }
    if case.contacts.is_none() {
        c.fail("statistics", "given without [contacts]", "hops are told from bed contacts: add a [contacts] table");
    }
    if case.domain.periodic_x.is_none() || case.domain.periodic_y.is_none() {
        c.fail(
            "statistics",
            "given without domain.periodic_x and domain.periodic_y",
            "a box periodic in x and y (the transport rate is per unit width of that box)",
        );
    }
    if !case.grains().iter().any(|g| !g.fixed) {
        c.fail("statistics", "given with no moving grain", "at least one grain that is not fixed");
    }
}

/// The `[fluid]` table: what each kind needs, density and one viscosity.
fn fluid_checks(c: &mut Checks, case: &Case) {
    let fluid = &case.fluid;
    if fluid.kind == FluidKind::Vacuum {
        if fluid.density != 0.0 {
            c.fail("fluid.density", fluid.density, "0 or absent for kind = \"vacuum\"");
        }
        if fluid.kinematic_viscosity.is_some() || fluid.dynamic_viscosity.is_some() {
            c.fail("fluid.kinematic_viscosity", "given", "absent for kind = \"vacuum\"");
        }
        for m in crate::systems::forces::registry::enabled(&case.forces).filter(|m| m.samples_fluid) {
            c.fail(format!("forces.{}", m.key), "on", "off in vacuum: it needs a fluid (give a [fluid] table)");
        }
    } else {
        c.positive("fluid.density", fluid.density, "[kg/m^3]");
    }
    match (fluid.kinematic_viscosity, fluid.dynamic_viscosity) {
        _ if fluid.kind == FluidKind::Vacuum => {}
        (Some(nu), None) => c.positive("fluid.kinematic_viscosity", nu, "[m^2/s]"),
        (None, Some(mu)) => c.positive("fluid.dynamic_viscosity", mu, "[Pa s]"),
        (Some(_), Some(_)) => c.fail(
            "fluid.kinematic_viscosity",
            "given together with fluid.dynamic_viscosity",
            "exactly one of kinematic_viscosity [m^2/s] and dynamic_viscosity [Pa s]",
        ),
        (None, None) => c.fail(
            "fluid.kinematic_viscosity",
            "missing",
            "exactly one of kinematic_viscosity [m^2/s] and dynamic_viscosity [Pa s]",
        ),
    }
    fluid_kind_keys(c, fluid);
}

/// The `[particles]` sources: each one's values, and at least one grain unless the scene is flow alone.
fn particles_checks(c: &mut Checks, case: &Case) {
    let p = &case.particles;
    for (i, g) in p.grains.iter().enumerate() {
        let key = |k: &str| format!("particles.grains[{i}].{k}");
        c.positive(key("diameter"), g.diameter, "[m]");
        c.positive(key("density"), g.density, "[kg/m^3]");
        c.finite_vec(key("position"), g.position, "[m]");
        c.finite_vec(key("velocity"), g.velocity, "[m/s]");
        c.finite_vec(key("spin"), g.spin, "[rad/s]");
    }
    if let Some(gn) = &p.generator {
        if gn.count == 0 {
            c.fail("particles.generator.count", 0, "an integer >= 1");
        }
        c.positive("particles.generator.diameter", gn.diameter, "[m]");
        c.positive("particles.generator.density", gn.density, "[kg/m^3]");
        c.finite_vec("particles.generator.region_min", gn.region_min, "[m]");
        c.finite_vec("particles.generator.region_max", gn.region_max, "[m]");
        c.finite_vec("particles.generator.velocity", gn.velocity, "[m/s]");
        if (0..3).any(|k| gn.region_max[k] < gn.region_min[k]) {
            c.fail(
                "particles.generator.region_max",
                format!("{:?}", gn.region_max),
                "each component >= the same component of region_min [m]",
            );
        }
    }
    if let Some(l) = &p.lattice {
        if l.counts.contains(&0) {
            c.fail("particles.lattice.counts", format!("{:?}", l.counts), "three integers >= 1");
        }
        c.positive("particles.lattice.spacing", l.spacing, "[m]");
        c.positive("particles.lattice.diameter", l.diameter, "[m]");
        c.positive("particles.lattice.density", l.density, "[kg/m^3]");
        c.non_negative("particles.lattice.jitter", l.jitter, "[m]");
        c.finite_vec("particles.lattice.origin", l.origin, "[m]");
        // Neighbours along an axis come closest when both are jittered toward each other.
        let closest = l.spacing - 2.0 * l.jitter;
        if l.counts.iter().any(|&n| n > 1) && l.spacing > 0.0 && closest < l.diameter {
            c.fail(
                "particles.lattice.spacing",
                l.spacing,
                &format!(
                    ">= diameter + 2 x jitter = {:e} m: neighbours would overlap (particles.lattice.diameter = {:e} m, particles.lattice.jitter = {:e} m)",
                    l.diameter + 2.0 * l.jitter,
                    l.diameter,
                    l.jitter
                ),
            );
        }
    }
    if let Some(h) = &p.hex_bed {
        if h.layers == 0 {
            c.fail("particles.hex_bed.layers", 0, "an integer >= 1");
        }
        c.positive("particles.hex_bed.diameter", h.diameter, "[m]");
        c.positive("particles.hex_bed.density", h.density, "[kg/m^3]");
        c.within("particles.hex_bed.jitter", h.jitter, 0.0, 0.2, "(fraction of the diameter)");
        c.finite("particles.hex_bed.base", h.base, "[m]");
        for (k, v) in h.extent.iter().enumerate() {
            if !(v.is_finite() && *v >= 2.0 * h.diameter) {
                c.fail(format!("particles.hex_bed.extent[{k}]"), v, "a length >= 2 diameters [m]");
            }
        }
    }
    let any_grain = !p.grains.is_empty()
        || p.generator.is_some()
        || p.lattice.is_some()
        || p.hex_bed.is_some()
        || !p.loaded_bed.is_empty();
    if !any_grain && case.fluid.kind != FluidKind::Les {
        c.fail(
            "particles",
            "no grains",
            "at least one [[particles.grains]] entry, a generator, lattice, hex_bed or bed_file",
        );
    }
}

/// The `[forces]` tables' own parameters.
fn forces_checks(c: &mut Checks, case: &Case) {
    if let Some(am) = &case.forces.added_mass {
        c.within("forces.added_mass.coefficient", am.coefficient, 0.0, 10.0, "(dimensionless; 0.5 for a sphere)");
    }

    if let Some(b) = &case.forces.basset {
        let (used, unused) = match b.method {
            BassetMethod::WindowTail => (("window_steps", b.window_steps), ("history_steps", b.history_steps)),
            _ => (("history_steps", b.history_steps), ("window_steps", b.window_steps)),
        };
        if unused.1.is_some() {
            c.fail(
                format!("forces.basset.{}", unused.0),
                "given",
                &format!("absent: method {:?} takes {}", b.method, used.0),
            );
        }
        if let Some(n) = used.1 {
            if !(2..=10_000_000).contains(&n) {
                c.fail(format!("forces.basset.{}", used.0), n, "2 <= value <= 1e7 steps");
            }
        }
        if let Some(every) = b.record_every.filter(|e| !(1..=1_000_000).contains(e)) {
            c.fail("forces.basset.record_every", every, "1 <= value <= 1e6 DEM steps");
        }
    }
}

/// The `[time]` and `[integrator]` tables.
fn time_checks(c: &mut Checks, case: &Case) {
    let t = &case.time;
    if t.dem_substeps == 0 {
        c.fail("time.dem_substeps", 0, "an integer >= 1");
    }
    // A held force must not outlive the fluid sample it was evaluated from.
    if t.coupling_substeps == 0 || t.coupling_substeps > t.dem_substeps.max(1) {
        c.fail(
            "time.coupling_substeps",
            t.coupling_substeps,
            &format!(
                "1 <= value <= time.dem_substeps = {} DEM steps (1 evaluates the fluid forces at every step)",
                t.dem_substeps
            ),
        );
    }
    c.positive("time.step", t.step, "[s]");
    c.positive("time.end", t.end, "[s]");
    c.positive("time.output_interval", t.output_interval, "[s]");
    if t.step > 0.0 && t.end > 0.0 && t.step > t.end {
        c.fail("time.step", t.step, &format!("<= time.end = {} [s]", t.end));
    }
    if t.step > 0.0 && t.output_interval > 0.0 && t.output_interval < t.step {
        c.fail("time.output_interval", t.output_interval, &format!(">= time.step = {} [s]", t.step));
    }
    if t.step > 0.0 && t.end / t.step > 1e10 {
        c.fail("time.step", t.step, &format!(">= time.end / 1e10 = {:e} [s] (at most 1e10 steps)", t.end / 1e10));
    }

    c.within(
        "integrator.crank_nicolson_alpha",
        case.integrator.crank_nicolson_alpha,
        ALPHA_STABLE_MIN,
        1.0,
        "(below 0.5 the drag update is only conditionally stable)",
    );
}

/// The `[output]` table.
fn output_checks(c: &mut Checks, case: &Case) {
    if let Some(path) = &case.output.path {
        if path.is_empty() {
            c.fail("output.path", "\"\"", "a file path ending in .mcap");
        }
    }
}

/// Memory per grain [bytes], about: its components with a Basset window (about 2.3 kB, as
/// `saltus check` reports), its share of the contact list and the contact system's copies.
const BYTES_PER_GRAIN: f64 = 3072.0;
/// Memory per LES cell [bytes], about: measured 290–300 B at 64³ and 128³ (peak resident size of
/// `saltus check`, which builds the flow).
const BYTES_PER_LES_CELL: f64 = 320.0;
/// The share of this machine's memory a case may ask for.
const MEMORY_SHARE: f64 = 0.8;

/// This machine's memory [bytes], where the system says (Linux).
fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    line.split_whitespace().nth(1)?.parse::<f64>().ok().map(|kb| kb * 1024.0)
}

/// Refuses a case whose grains or grid would not fit in this machine's memory, from the keys
/// alone, before anything is built; true when it fits (or the memory is unknown).
fn memory_check(c: &mut Checks, case: &Case) -> bool {
    let Some(have) = machine_memory() else { return true };
    let p = &case.particles;
    let mut parts: Vec<(&str, f64)> = vec![
        ("particles.grains", p.grains.len() as f64 + p.loaded_bed.len() as f64),
        ("particles.generator.count", p.generator.as_ref().map_or(0.0, |g| g.count as f64)),
        ("particles.lattice.counts", p.lattice.as_ref().map_or(0.0, |l| l.counts.iter().map(|&n| n as f64).product())),
        (
            "particles.hex_bed.extent",
            p.hex_bed.as_ref().map_or(0.0, |h| {
                // Close-packed rows: one grain per diameter along x, a row every sqrt(3)/2 D.
                let per_layer = (h.extent[0] / h.diameter).max(1.0) * (h.extent[1] / (0.866 * h.diameter)).max(1.0);
                h.layers as f64 * per_layer
            }),
        ),
    ];
    for part in &mut parts {
        part.1 *= BYTES_PER_GRAIN;
    }
    if let Some(les) = case.fluid.les.as_ref().filter(|_| case.fluid.kind == FluidKind::Les) {
        parts.push(("fluid.les.cells", les.cells.iter().map(|&n| n as f64).product::<f64>() * BYTES_PER_LES_CELL));
    }
    let need: f64 = parts.iter().map(|p| p.1).sum();
    if need <= MEMORY_SHARE * have {
        return true;
    }
    let (key, most) = parts.iter().copied().fold(("particles", 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let gib = |b: f64| b / (1u64 << 30) as f64;
    c.fail(
        key,
        format!("{:.3e} GiB of {:.3e} GiB needed", gib(most), gib(need)),
        &format!(
            "a case that fits in {:.0} % of this machine's {:.1} GiB (about {BYTES_PER_GRAIN} B per grain, {BYTES_PER_LES_CELL} B per LES cell); refused before anything is allocated",
            100.0 * MEMORY_SHARE,
            gib(have)
        ),
    );
    false
}

pub(super) fn problems(case: &Case) -> Vec<Invalid> {
    let mut c = Checks::default();
    // Before any check that builds the grains: a case beyond the machine is refused on its keys.
    if !memory_check(&mut c, case) {
        return c.into_problems();
    }
    if case.name.is_empty() || case.name.contains(['/', '\\']) {
        c.fail("name", format!("{:?}", case.name), "a non-empty name without path separators");
    }
    c.finite_vec("gravity", case.gravity, "[m/s^2]");
    fluid_checks(&mut c, case);
    particles_checks(&mut c, case);
    // The sources' grains are built only from valid keys.
    if c.is_empty() {
        super::validate_grains::grain_checks(&mut c, case);
    }
    forces_checks(&mut c, case);
    contacts_checks(&mut c, case);
    super::surfaces::surface_checks(&mut c, case);
    statistics_checks(&mut c, case);
    if let Some(les) = &case.fluid.les {
        super::validate_les::les_checks(&mut c, case, les);
    }
    time_checks(&mut c, case);
    output_checks(&mut c, case);
    c.into_problems()
}
