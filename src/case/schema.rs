//! Case-file schema. Every key, its unit, default and allowed range are listed in the README's
//! case-file reference; presence of a table under `[forces]` switches that force on.

use crate::forces::basset::BassetMethod;
use crate::forces::drag::DragLaw;
use crate::forces::lift::SpinLift;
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
    LinearShear,
    LogLaw,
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
    /// `uniform`: velocity at t = 0 [m/s]; `linear_shear`: velocity at the reference height.
    pub velocity: Option<[f64; 3]>,
    /// `uniform`: constant acceleration [m/s^2].
    pub acceleration: Option<[f64; 3]>,
    /// `uniform`: amplitude of a sinusoidal oscillation added to the velocity [m/s].
    pub oscillation_amplitude: Option<[f64; 3]>,
    /// `uniform`: frequency of that oscillation [Hz].
    pub oscillation_frequency: Option<f64>,
    /// `linear_shear`: dU_x/dz [1/s].
    pub shear_rate: Option<f64>,
    /// `linear_shear`: height where U = `velocity` [m].
    pub reference_height: Option<f64>,
    /// `log_law`: friction velocity u* [m/s].
    pub friction_velocity: Option<f64>,
    /// `log_law`: roughness length z0 [m]; give this or `roughness_height`.
    pub roughness_length: Option<f64>,
    /// `log_law`: equivalent sand roughness ks [m] (z0 = nu/(9 u*) + ks/30).
    pub roughness_height: Option<f64>,
    /// `log_law`: height of the bed [m].
    pub bed_level: Option<f64>,
    /// `log_law`: zero-plane height above the bed level [m].
    pub displacement: Option<f64>,
    /// `log_law`: flow depth [m]; without it, no driving pressure gradient or stress divergence.
    pub depth: Option<f64>,
}

impl FluidSpec {
    /// The keys each kind takes beyond density and viscosity; any other given key is refused.
    pub fn keys_of(kind: FluidKind) -> &'static [&'static str] {
        match kind {
            FluidKind::Quiescent => &[],
            FluidKind::Uniform => &["velocity", "acceleration", "oscillation_amplitude", "oscillation_frequency"],
            FluidKind::LinearShear => &["velocity", "shear_rate", "reference_height"],
            FluidKind::LogLaw => {
                &["friction_velocity", "roughness_length", "roughness_height", "bed_level", "displacement", "depth"]
            }
        }
    }

    /// The kind-specific keys this table gives, by name.
    pub fn given_keys(&self) -> Vec<&'static str> {
        let mut k = Vec::new();
        let mut add = |name, present: bool| {
            if present {
                k.push(name)
            }
        };
        add("velocity", self.velocity.is_some());
        add("acceleration", self.acceleration.is_some());
        add("oscillation_amplitude", self.oscillation_amplitude.is_some());
        add("oscillation_frequency", self.oscillation_frequency.is_some());
        add("shear_rate", self.shear_rate.is_some());
        add("reference_height", self.reference_height.is_some());
        add("friction_velocity", self.friction_velocity.is_some());
        add("roughness_length", self.roughness_length.is_some());
        add("roughness_height", self.roughness_height.is_some());
        add("bed_level", self.bed_level.is_some());
        add("displacement", self.displacement.is_some());
        add("depth", self.depth.is_some());
        k
    }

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
    pub pressure_gradient: Option<NoKeys>,
    pub viscous_stress: Option<NoKeys>,
    pub buoyancy_gravity: Option<NoKeys>,
    pub lift: Option<LiftSpec>,
    pub added_mass: Option<AddedMassSpec>,
    pub basset: Option<BassetSpec>,
    pub rotational_drag: Option<NoKeys>,
}

impl ForcesSpec {
    /// Names of the forces that are on, in schedule order.
    pub fn enabled(&self) -> Vec<&'static str> {
        [
            ("drag", self.drag.is_some()),
            ("pressure_gradient", self.pressure_gradient.is_some()),
            ("viscous_stress", self.viscous_stress.is_some()),
            ("buoyancy_gravity", self.buoyancy_gravity.is_some()),
            ("lift", self.lift.is_some()),
            ("added_mass", self.added_mass.is_some()),
            ("basset", self.basset.is_some()),
            ("rotational_drag", self.rotational_drag.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, on)| on.then_some(name))
        .collect()
    }

    /// Whether any force needs the fluid sampled at the particles.
    pub fn needs_fluid_sample(&self) -> bool {
        self.enabled().iter().any(|f| *f != "buoyancy_gravity")
    }
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    #[serde(default)]
    pub law: DragLaw,
}

/// A force switch that takes no keys.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoKeys {}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftSpec {
    /// How the spin part is sized: `equilibrium` (the supplement's) or `tracked`.
    #[serde(default)]
    pub spin: SpinLift,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BassetSpec {
    pub method: BassetMethod,
    /// Grünwald methods: steps of history kept (older increments are dropped).
    pub history_steps: Option<u64>,
    /// window_tail: steps in the window (older history goes to the exponential tail).
    pub window_steps: Option<u64>,
}

impl BassetSpec {
    /// Default history of the Grünwald methods, in steps.
    pub const DEFAULT_HISTORY_STEPS: u64 = 100_000;
    /// Default window of window_tail, in steps.
    pub const DEFAULT_WINDOW_STEPS: u64 = 64;

    /// Steps of history (Grünwald) or of window (window_tail).
    pub fn length(&self) -> u64 {
        match self.method {
            BassetMethod::WindowTail => self.window_steps.unwrap_or(Self::DEFAULT_WINDOW_STEPS),
            _ => self.history_steps.unwrap_or(Self::DEFAULT_HISTORY_STEPS),
        }
    }
}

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
