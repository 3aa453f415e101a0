//! Case-file schema. Every key, its unit, default and allowed range are listed in the README's
//! case-file reference; presence of a table under `[forces]` switches that force on.

use crate::forces::drag::DragLaw;
use serde::Deserialize;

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
    pub fluid: FluidSpec,
    pub particles: ParticlesSpec,
    #[serde(default)]
    pub forces: ForcesSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub integrator: IntegratorSpec,
    #[serde(default)]
    pub output: OutputSpec,
}

fn default_name() -> String {
    "saltus".into()
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

/// Which prescribed fluid field the scene has.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FluidKind {
    Quiescent,
    Uniform,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    pub kind: FluidKind,
    /// Fluid density [kg/m^3].
    pub density: f64,
    /// Kinematic viscosity [m^2/s]; give this or `dynamic_viscosity`.
    pub kinematic_viscosity: Option<f64>,
    /// Dynamic viscosity [Pa s]; give this or `kinematic_viscosity`.
    pub dynamic_viscosity: Option<f64>,
    /// Velocity of a `uniform` flow [m/s].
    pub velocity: Option<[f64; 3]>,
}

impl FluidSpec {
    /// Kinematic viscosity [m^2/s], from whichever viscosity the case gave.
    pub fn nu(&self) -> f64 {
        match (self.kinematic_viscosity, self.dynamic_viscosity) {
            (Some(nu), _) => nu,
            (None, Some(mu)) => mu / self.density,
            (None, None) => f64::NAN,
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSpec {
    /// Grains listed one by one (`[[particles.grains]]`).
    #[serde(default)]
    pub grains: Vec<GrainSpec>,
    /// Grains drawn at random in a box.
    pub generator: Option<GeneratorSpec>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrainSpec {
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Initial centre [m].
    pub position: [f64; 3],
    /// Initial velocity [m/s].
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial angular velocity [rad/s].
    #[serde(default)]
    pub spin: [f64; 3],
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorSpec {
    /// Number of grains.
    pub count: u32,
    /// Seed of the position draw: the same seed gives the same grains.
    #[serde(default)]
    pub seed: u64,
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Lower corner of the box the centres are drawn in [m].
    pub region_min: [f64; 3],
    /// Upper corner [m].
    pub region_max: [f64; 3],
    /// Initial velocity of every grain [m/s].
    #[serde(default)]
    pub velocity: [f64; 3],
}

/// Forces switched on: a present table is on, an absent one is off.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcesSpec {
    pub drag: Option<DragSpec>,
    pub buoyancy_gravity: Option<BuoyancyGravitySpec>,
    pub added_mass: Option<AddedMassSpec>,
}

impl ForcesSpec {
    /// Names of the forces that are on, in schedule order.
    pub fn enabled(&self) -> Vec<&'static str> {
        let mut on = Vec::new();
        if self.drag.is_some() {
            on.push("drag");
        }
        if self.buoyancy_gravity.is_some() {
            on.push("buoyancy_gravity");
        }
        if self.added_mass.is_some() {
            on.push("added_mass");
        }
        on
    }
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    #[serde(default)]
    pub law: DragLaw,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuoyancyGravitySpec {}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddedMassSpec {
    /// Added-mass coefficient C_m (dimensionless).
    #[serde(default = "default_added_mass_coefficient")]
    pub coefficient: f64,
}

impl Default for AddedMassSpec {
    fn default() -> Self {
        Self { coefficient: default_added_mass_coefficient() }
    }
}

fn default_added_mass_coefficient() -> f64 {
    crate::forces::added_mass::SPHERE_ADDED_MASS_COEFFICIENT
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Particle time step [s].
    pub step: f64,
    /// Simulated duration [s].
    pub end: f64,
    /// Interval between recorded frames [s].
    pub output_interval: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// Implicitness of the drag update (supplement eqs. 31–34), in [0.5, 1].
    #[serde(default = "default_alpha")]
    pub crank_nicolson_alpha: f64,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        Self { crank_nicolson_alpha: default_alpha() }
    }
}

fn default_alpha() -> f64 {
    0.5
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// MCAP file to write; default `<name>.mcap` in the working directory.
    pub path: Option<String>,
}

impl Case {
    /// The output file this case writes when the command line names none.
    pub fn output_path(&self) -> String {
        self.output.path.clone().unwrap_or_else(|| format!("{}.mcap", self.name))
    }

    /// Number of particle steps to reach `time.end`.
    pub fn step_count(&self) -> u64 {
        (self.time.end / self.time.step - 1e-9).ceil().max(0.0) as u64
    }
}
