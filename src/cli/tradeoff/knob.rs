//! A knob of `saltus tradeoff`: a case key (a dotted path into the case file) or a derived knob,
//! and the case text each of its settings makes.

use saltus::case::{Case, CaseError};
use saltus::contact::{ElasticMaterial, rayleigh_time};
use toml::{Table, Value};

/// Derived knobs: they set case keys from a quantity the user thinks in.
pub const DERIVED: [(&str, &str); 4] = [
    (
        "dem_step_of_rayleigh",
        "the DEM step as a fraction of the smallest grain's Rayleigh time (sets time.step, or time.dem_substeps under a resolved flow)",
    ),
    (
        "softened_youngs_modulus",
        "contacts.youngs_modulus [Pa] with the DEM step kept at the case's fraction of the Rayleigh time (T_R ~ E^-1/2)",
    ),
    ("force_off", "a force switched off by its key (\"none\": every force of the case on)"),
    (
        "dem_substeps",
        "DEM steps per fluid step with the DEM step held (sets time.dem_substeps and time.step = substeps x the DEM step): how often the fluid is sampled",
    ),
];

/// A case file's text with one knob set.
pub fn apply(text: &str, origin: &str, knob: &str, value: &Value) -> Result<Case, String> {
    let mut table: Table = toml::from_str(text).map_err(|e| format!("{origin}: {e}"))?;
    match knob {
        "dem_step_of_rayleigh" => {
            let f = value.as_float().or_else(|| value.as_integer().map(|i| i as f64));
            let f = f
                .filter(|f| *f > 0.0)
                .ok_or_else(|| format!("--knob dem_step_of_rayleigh: value {value}: allowed a number > 0"))?;
            let case = parse(&table, origin)?;
            let t_r = smallest_rayleigh_time(&case)
                .ok_or("--knob dem_step_of_rayleigh: the case has no [contacts], so no Rayleigh time")?;
            set_dem_step(&mut table, &case, f * t_r)?;
        }
        "softened_youngs_modulus" => {
            let e = value.as_float().or_else(|| value.as_integer().map(|i| i as f64));
            let e = e
                .filter(|e| *e > 0.0)
                .ok_or_else(|| format!("--knob softened_youngs_modulus: value {value}: allowed a modulus > 0 [Pa]"))?;
            let case = parse(&table, origin)?;
            let k = case.contacts.as_ref().ok_or("--knob softened_youngs_modulus: the case has no [contacts]")?;
            let step = case.dem_step() * (k.youngs_modulus / e).sqrt();
            set(&mut table, "contacts.youngs_modulus", Value::Float(e))?;
            set_dem_step(&mut table, &case, step)?;
        }
        "dem_substeps" => {
            let n = value
                .as_integer()
                .filter(|n| *n >= 1)
                .ok_or_else(|| format!("--knob dem_substeps: value {value}: allowed a whole number >= 1"))?;
            let case = parse(&table, origin)?;
            set(&mut table, "time.step", Value::Float(case.dem_step() * n as f64))?;
            set(&mut table, "time.dem_substeps", Value::Integer(n))?;
            // A coupling interval is never longer than the fluid step it lies in.
            set(&mut table, "time.coupling_substeps", Value::Integer((case.coupling_every() as i64).min(n)))?;
        }
        "force_off" => {
            let key = value
                .as_str()
                .ok_or_else(|| format!("--knob force_off: value {value}: allowed a force key or \"none\""))?;
            if key != "none" {
                let forces = table.get_mut("forces").and_then(Value::as_table_mut);
                if forces.and_then(|f| f.remove(key)).is_none() {
                    let case = parse(&table, origin)?;
                    let on: Vec<_> = saltus::systems::forces::registry::enabled(&case.forces).map(|m| m.key).collect();
                    return Err(format!(
                        "--knob force_off: value \"{key}\": not a force of this case; allowed \"none\", {}",
                        on.join(", ")
                    ));
                }
            }
        }
        path => set(&mut table, path, value.clone())?,
    }
    // A sweep writes no output: a frame interval below a coarser step would refuse for nothing.
    if let Some(time) = table.get_mut("time").and_then(Value::as_table_mut) {
        let float = |v: Option<&Value>| v.and_then(number);
        if let (Some(step), Some(interval)) = (float(time.get("step")), float(time.get("output_interval"))) {
            time.insert("output_interval".into(), Value::Float(interval.max(step)));
        }
    }
    parse(&table, origin)
}

/// A TOML number, integer or float, as f64.
fn number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Sets the DEM step [s]: `time.step` for a case that steps the grains alone, else the
/// substeps per fluid step nearest to it. A coupling interval and a Basset record interval the
/// case sets keep their lengths in time, as nearly as whole DEM steps allow.
fn set_dem_step(table: &mut Table, case: &Case, step: f64) -> Result<(), String> {
    if case.time.dem_substeps > 1 {
        let substeps = (case.time.step / step).round().max(1.0) as i64;
        set(table, "time.dem_substeps", Value::Integer(substeps))?;
        let new_step = case.time.step / substeps as f64;
        let coupling = (case.coupling_every() as f64 * case.dem_step() / new_step).round().clamp(1.0, substeps as f64);
        set(table, "time.coupling_substeps", Value::Integer(coupling as i64))?;
        // So does a Basset record interval the case sets.
        match case.forces.basset.as_ref().and_then(|b| b.record_every) {
            Some(every) => {
                let every = (every as f64 * case.dem_step() / new_step).round().max(1.0);
                set(table, "forces.basset.record_every", Value::Integer(every as i64))
            }
            None => Ok(()),
        }
    } else {
        set(table, "time.step", Value::Float(step))
    }
}

/// Reads one `--values` entry as a TOML literal (`1e-6`, `[32, 12, 32]`, `"wale"`); a bare
/// word that is not one is taken as a string, so `window_tail` works unquoted.
pub fn parse_value(text: &str) -> Value {
    let text = text.trim();
    match toml::from_str::<Table>(&format!("v = {text}")) {
        Ok(mut t) => t.remove("v").unwrap_or(Value::String(text.into())),
        Err(_) => Value::String(text.into()),
    }
}

/// The settings of `--values`, separated by `;`.
pub fn parse_values(list: &str) -> Vec<Value> {
    list.split(';').filter(|s| !s.trim().is_empty()).map(parse_value).collect()
}

/// A setting as the tables show it: strings without quotes.
pub fn label(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn parse(table: &Table, origin: &str) -> Result<Case, String> {
    let text = toml::to_string(table).map_err(|e| e.to_string())?;
    // One line: the refusal goes into a table row.
    Case::from_toml_str(&text, origin).map_err(|e: CaseError| e.to_string().replace('\n', ";"))
}

/// Sets the dotted `path` (e.g. `forces.basset.window_steps`) to `value`, making missing tables;
/// refuses a path through a non-table.
fn set(table: &mut Table, path: &str, value: Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("--knob {path}: not a key path (e.g. forces.basset.window_steps)"));
    }
    let (last, tables) = parts.split_last().expect("split gives one part at least");
    let mut t = table;
    for (i, p) in tables.iter().enumerate() {
        let entry = t.entry(p.to_string()).or_insert_with(|| Value::Table(Table::new()));
        t = entry.as_table_mut().ok_or_else(|| format!("--knob {path}: {} is not a table", parts[..=i].join(".")))?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// The smallest Rayleigh time of the case's grains [s], None without contacts.
fn smallest_rayleigh_time(case: &Case) -> Option<f64> {
    let k = case.contacts.as_ref()?;
    let mat = ElasticMaterial { youngs_modulus: k.youngs_modulus, poisson_ratio: k.poisson_ratio };
    case.grains().iter().map(|g| rayleigh_time(0.5 * g.diameter, g.density, &mat)).reduce(f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SETTLING: &str = include_str!("../../../cases/settling_grain.toml");

    #[test]
    fn values_are_toml_literals_and_bare_words_are_strings() {
        let v = parse_values("1e-4; 2 ;[32, 12, 32];\"wale\";window_tail");
        assert_eq!(v[0], Value::Float(1e-4));
        assert_eq!(v[1], Value::Integer(2));
        assert_eq!(v[2].as_array().map(|a| a.len()), Some(3));
        assert_eq!(v[3], Value::String("wale".into()));
        assert_eq!(v[4], Value::String("window_tail".into()));
    }

    #[test]
    fn a_key_path_sets_the_case_key_and_makes_missing_tables() {
        let c = apply(SETTLING, "settling", "time.step", &Value::Float(2e-4)).unwrap();
        assert_eq!(c.time.step, 2e-4);
        let c = apply(SETTLING, "settling", "integrator.crank_nicolson_alpha", &Value::Float(0.6)).unwrap();
        assert_eq!(c.integrator.crank_nicolson_alpha, 0.6);
        let c = apply(SETTLING, "settling", "forces.pressure_gradient", &Value::Table(Table::new())).unwrap();
        assert!(c.forces.pressure_gradient.is_some());
    }

    #[test]
    fn bad_knobs_and_values_are_refused_with_the_key_and_the_allowed_range() {
        let e = apply(SETTLING, "settling", "time.stepp", &Value::Float(1e-4)).unwrap_err();
        assert!(e.contains("stepp"), "{e}");
        let e = apply(SETTLING, "settling", "time.step", &Value::Float(-1.0)).unwrap_err();
        assert!(e.contains("time.step") && e.contains("allowed"), "{e}");
        let e = apply(SETTLING, "settling", "force_off", &Value::String("lift".into())).unwrap_err();
        assert!(e.contains("drag, buoyancy_gravity, added_mass"), "{e}");
        let e = apply(SETTLING, "settling", "dem_step_of_rayleigh", &Value::Float(0.1)).unwrap_err();
        assert!(e.contains("[contacts]"), "{e}");
        let e = apply(SETTLING, "settling", "time..step", &Value::Float(0.1)).unwrap_err();
        assert!(e.contains("key path"), "{e}");
    }

    #[test]
    fn dem_substeps_keeps_the_dem_step_and_stretches_the_fluid_step() {
        let hex = include_str!("../../../cases/saltation_loglaw_hex_t2.toml");
        let base = Case::from_toml_str(hex, "hex").unwrap();
        for n in [1, 5, 50] {
            let c = apply(hex, "hex", "dem_substeps", &Value::Integer(n)).unwrap();
            assert_eq!(c.time.dem_substeps as i64, n);
            assert!((c.dem_step() - base.dem_step()).abs() <= 1e-15 * base.dem_step(), "{}", c.dem_step());
        }
        let e = apply(hex, "hex", "dem_substeps", &Value::Float(2.5)).unwrap_err();
        assert!(e.contains("whole number"), "{e}");
    }

    #[test]
    fn force_off_removes_one_force_and_none_keeps_them() {
        let c = apply(SETTLING, "settling", "force_off", &Value::String("added_mass".into())).unwrap();
        assert!(c.forces.added_mass.is_none() && c.forces.drag.is_some());
        let c = apply(SETTLING, "settling", "force_off", &Value::String("none".into())).unwrap();
        assert!(c.forces.added_mass.is_some());
    }
}
