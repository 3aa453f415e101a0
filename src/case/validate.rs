//! Range checks on a parsed case. Each check names the key, the value and the allowed range.

use super::error::Invalid;
use super::schema::{Case, FluidKind, FluidSpec};
use crate::forces::basset::BassetMethod;
use crate::integrate::crank_nicolson::ALPHA_STABLE_MIN;

struct Checks(Vec<Invalid>);

impl Checks {
    fn fail(&mut self, key: impl Into<String>, value: impl std::fmt::Display, allowed: &str) {
        self.0.push(Invalid { key: key.into(), value: value.to_string(), allowed: allowed.into() });
    }

    fn positive(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !(v.is_finite() && v > 0.0) {
            self.fail(key, v, &format!("a finite number > 0 {unit}"));
        }
    }

    fn within(&mut self, key: impl Into<String>, v: f64, lo: f64, hi: f64, unit: &str) {
        if !(v.is_finite() && v >= lo && v <= hi) {
            self.fail(key, v, &format!("{lo} <= value <= {hi} {unit}"));
        }
    }

    fn finite(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !v.is_finite() {
            self.fail(key, v, &format!("a finite number {unit}"));
        }
    }

    fn non_negative(&mut self, key: impl Into<String>, v: f64, unit: &str) {
        if !(v.is_finite() && v >= 0.0) {
            self.fail(key, v, &format!("a finite number >= 0 {unit}"));
        }
    }

    fn finite_vec(&mut self, key: impl Into<String>, v: [f64; 3], unit: &str) {
        if v.iter().any(|c| !c.is_finite()) {
            self.fail(key, format!("{v:?}"), &format!("three finite numbers {unit}"));
        }
    }
}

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
        FluidKind::Quiescent => {}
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

pub(super) fn problems(case: &Case) -> Vec<Invalid> {
    let mut c = Checks(Vec::new());
    if case.name.is_empty() || case.name.contains(['/', '\\']) {
        c.fail("name", format!("{:?}", case.name), "a non-empty name without path separators");
    }
    c.finite_vec("gravity", case.gravity, "[m/s^2]");

    let fluid = &case.fluid;
    c.positive("fluid.density", fluid.density, "[kg/m^3]");
    match (fluid.kinematic_viscosity, fluid.dynamic_viscosity) {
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
    fluid_kind_keys(&mut c, fluid);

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
    if p.grains.is_empty() && p.generator.is_none() {
        c.fail("particles", "no grains", "at least one [[particles.grains]] entry or a [particles.generator]");
    }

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
    }

    let t = &case.time;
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

    if let Some(path) = &case.output.path {
        if path.is_empty() {
            c.fail("output.path", "\"\"", "a file path ending in .mcap");
        }
    }
    c.0
}
