//! The case file's top level: the scene's name, gravity and periodic domain, and the tables
//! each room of `src/case/` holds (its keys, reference rows, defaults and checks). The
//! case-file reference (docs/guide/case-files.md) is generated from those rows
//! (`saltus schema --markdown`).

use super::contacts::{ContactsSpec, WallSpec};
use super::domain::DomainSpec;
use super::fluid::FluidSpec;
use super::forces::ForcesSpec;
use super::key::Key;
use super::particles::ParticlesSpec;
use super::statistics::StatisticsSpec;
use super::time::{IntegratorSpec, OutputSpec, TimeSpec};
pub use crate::bed::{GrainSpec, HexBedSpec, LatticeSpec};
use serde::Deserialize;

/// The reference rows of the top-level keys.
#[rustfmt::skip]
pub(super) const KEYS: &[Key] = &[
    Key { name: "`extends`", unit: "–", default: "absent", allowed: "a case file's path (as given, or beside this file)", meaning: "this case is that one with this file's keys over it: tables merge key by key, any other value replaces the base's; the run's output attaches the merged case" },
    Key { name: "`name`", unit: "–", default: r#"`"saltus"`"#, allowed: "non-empty, no `/`", meaning: "scenario name; default output `<name>.mcap`" },
    Key { name: "`description`", unit: "–", default: r#"`""`"#, allowed: "text", meaning: "shown by `check`" },
    Key { name: "`gravity`", unit: "m/s²", default: "`[0, 0, -9.81]`", allowed: "finite", meaning: "gravitational acceleration (z up); acts through `[forces.buoyancy_gravity]`" },
];

/// One scene.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Scenario name; the default output file is `<name>.mcap`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Free text shown by `saltus check`.
    #[serde(default)]
    pub description: String,
    /// Gravitational acceleration [m/s^2], a vector (z up by convention).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// The carrier fluid; absent = vacuum (a dry granular scene).
    #[serde(default)]
    pub fluid: FluidSpec,
    /// The grains; absent = none (a fluid-only scene).
    #[serde(default)]
    pub particles: ParticlesSpec,
    #[serde(default)]
    pub forces: ForcesSpec,
    /// Grain contacts (Hertz–Mindlin); absent = grains pass through each other.
    pub contacts: Option<ContactsSpec>,
    /// Plane walls (`[[walls]]`); they take part only when contacts are on.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Fixed surfaces that are not planes (`[[surfaces]]`: heightfield, mesh, box, ball,
    /// cylinder); they take part only when contacts are on.
    #[serde(default)]
    pub surfaces: Vec<super::SurfaceSpec>,
    /// Periodic directions of the domain.
    #[serde(default)]
    pub domain: DomainSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub integrator: IntegratorSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// Hop statistics and transport rate computed during the run; absent = none.
    pub statistics: Option<StatisticsSpec>,
}

fn default_name() -> String {
    "saltus".into()
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

impl Case {
    /// The output file this case writes when the command line names none.
    pub fn output_path(&self) -> String {
        self.output.path.clone().unwrap_or_else(|| format!("{}.mcap", self.name))
    }

    /// The DEM (particle) step [s].
    pub fn dem_step(&self) -> f64 {
        self.time.dem_step()
    }

    /// DEM steps over which a moving grain's fluid forces are held (`time.coupling_substeps`).
    pub fn coupling_every(&self) -> u64 {
        self.time.coupling_substeps.max(1) as u64
    }

    /// DEM steps between Basset history records: `forces.basset.record_every`, else 1 (every
    /// step; also when Basset is off).
    pub fn basset_record_every(&self) -> u64 {
        self.forces.basset.as_ref().and_then(|b| b.record_every).unwrap_or(1).max(1)
    }

    /// Number of particle steps to reach `time.end`.
    pub fn step_count(&self) -> u64 {
        (self.time.end / self.dem_step() - 1e-9).ceil().max(0.0) as u64
    }
}
