//! Case-file schema. Every key, its unit, default and allowed range are listed in the case-file
//! reference (docs/guide/case-files.md); presence of a table under `[forces]` switches that force on.

pub use crate::bed::{GrainSpec, HexBedSpec, LatticeSpec};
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

/// Saltation statistics (`[statistics]`): hops detected from each moving grain's bed contacts
/// and height, and the bedload transport rate, written beside the MCAP file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatisticsSpec {
    /// Start of the statistics [s]: hops that lift off before it and the flux before it are
    /// discarded (the start-up of the flow and of the grains' motion).
    #[serde(default)]
    pub start: f64,
    /// Centre height of a grain resting on the bed's top layer [m].
    pub rest_level: f64,
    /// Height of the tops of the bed's top-layer grains [m].
    pub bed_top: f64,
    /// A flight is a hop once the grain's centre rose this many diameters above its lift-off height.
    #[serde(default = "default_lift_off")]
    pub lift_off: f64,
    /// Critical Shields number the flume comparison normalises with (Sklar & Dietrich 2004: 0.03).
    #[serde(default = "default_comparison_threshold")]
    pub theta_c_comparison: f64,
    /// Length of the batches of the transport rate's batch-means error [s].
    #[serde(default = "default_batch")]
    pub batch: f64,
    /// Speed above which a loose grain counts as moving for the top-view mean velocity [m/s];
    /// absent: a tenth of `sqrt(R g D)` of the scene's grains.
    pub moving_speed: Option<f64>,
}

fn default_lift_off() -> f64 {
    0.25
}
fn default_comparison_threshold() -> f64 {
    crate::saltation::flume::SKLAR_DIETRICH_THRESHOLD
}
fn default_batch() -> f64 {
    0.05
}

fn default_name() -> String {
    "saltus".into()
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

/// Which prescribed fluid field the scene has.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FluidKind {
    /// No fluid: only gravity and contacts act.
    #[default]
    Vacuum,
    Quiescent,
    Uniform,
    LinearShear,
    LogLaw,
    /// A resolved turbulent channel flow (`[fluid.les]`).
    Les,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    pub kind: FluidKind,
    /// Fluid density [kg/m^3]; 0 for vacuum.
    #[serde(default)]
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
    /// `les`: the resolved flow.
    pub les: Option<super::les::LesSpec>,
}

impl FluidSpec {
    /// The keys each kind takes beyond density and viscosity; any other given key is refused.
    pub fn keys_of(kind: FluidKind) -> &'static [&'static str] {
        match kind {
            FluidKind::Vacuum | FluidKind::Quiescent => &[],
            FluidKind::Uniform => &["velocity", "acceleration", "oscillation_amplitude", "oscillation_frequency"],
            FluidKind::LinearShear => &["velocity", "shear_rate", "reference_height"],
            FluidKind::LogLaw => {
                &["friction_velocity", "roughness_length", "roughness_height", "bed_level", "displacement", "depth"]
            }
            FluidKind::Les => &["les"],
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
        add("les", self.les.is_some());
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

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSpec {
    /// Grains listed one by one (`[[particles.grains]]`).
    #[serde(default)]
    pub grains: Vec<GrainSpec>,
    /// Grains drawn at random in a box.
    pub generator: Option<GeneratorSpec>,
    /// Grains on a simple cubic lattice with seeded jitter.
    pub lattice: Option<LatticeSpec>,
    /// Jittered hexagonal (close-packed) layers of fixed bed grains.
    pub hex_bed: Option<HexBedSpec>,
    /// A bed saved by `saltus bed` (CSV), loaded as grains.
    pub bed_file: Option<BedFileSpec>,
    /// The grains read from `bed_file` when the case was loaded.
    #[serde(skip)]
    pub loaded_bed: Vec<GrainSpec>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BedFileSpec {
    /// CSV written by `saltus bed` (relative to the working directory, or else to the case
    /// file's folder).
    pub path: String,
    /// Grains whose centres lie below this height [m] are loaded as fixed.
    pub fixed_below: Option<f64>,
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
    /// DEM steps between history records (default 1: every step, whatever the coupling
    /// interval). Between records the history part of the force is held and only the slip
    /// change since the last record is added, which costs O(1) instead of the window's sum; the
    /// window and history lengths count records.
    pub record_every: Option<u64>,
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

/// Hertz–Mindlin contacts (supplement eqs. 22–30) between grains, walls and fixed grains.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactsSpec {
    /// Young's modulus of the grains [Pa]; quartz by default (fused silica 73.1 GPa).
    #[serde(default = "default_youngs")]
    pub youngs_modulus: f64,
    /// Poisson's ratio of the grains.
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Coefficient of restitution e in (0, 1]; 1 switches damping off.
    #[serde(default = "default_restitution")]
    pub restitution: f64,
    /// Coulomb friction coefficient; 0 switches the tangential slot off.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Rolling friction coefficient; absent or 0 = no rolling resistance.
    #[serde(default)]
    pub rolling_friction: f64,
    /// `zero` (default): the normal force never pulls; `attractive`: it may at the end of contact.
    #[serde(default)]
    pub normal_floor: crate::contact::NormalFloor,
    /// Largest DEM step as a fraction of the Rayleigh time.
    #[serde(default = "default_rayleigh_fraction")]
    pub max_step_fraction_of_rayleigh: f64,
    /// Run even if the DEM step exceeds that fraction.
    #[serde(default)]
    pub allow_large_step: bool,
    /// Threads computing the contact forces: 1 (default), 0 = every available core.
    #[serde(default = "default_contact_threads")]
    pub threads: usize,
    /// Which detector lists the candidate pairs: `cells` (default, the faster) or `rapier`.
    #[serde(default)]
    pub detection: Detection,
    /// Detection skin as a fraction of the smallest grain diameter: pairs closer than touching
    /// plus this are candidates. A speed knob only (every touching pair is found at any skin):
    /// wider, the detector works less often and the force loop tests more pairs that are apart.
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// How the damping slot's restitution is set: `constant` (`restitution` for every contact)
    /// or `stokes` (from the impact Stokes number at each contact's first touch).
    #[serde(default)]
    pub restitution_model: crate::contact::RestitutionModel,
}

fn default_skin() -> f64 {
    0.2
}

/// The contact detector. Both list every touching pair (`tests/contact_detection.rs`) and give
/// the same forces; they differ in speed (docs/benchmarks/contacts.md).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Detection {
    /// Rapier's broad phase (a tree of boxes with change detection), fed moved boxes each step.
    Rapier,
    /// Saltus's Verlet list on a cell grid, rebuilt once a grain has moved half its skin: the
    /// default, faster than Rapier's tree on every workload of the contact benchmark.
    #[default]
    Cells,
}

fn default_contact_threads() -> usize {
    1
}

fn default_youngs() -> f64 {
    73.1e9
}
fn default_poisson() -> f64 {
    0.17
}
fn default_restitution() -> f64 {
    0.95
}
fn default_friction() -> f64 {
    0.9
}
fn default_rayleigh_fraction() -> f64 {
    0.2
}

/// A plane wall through `point` with unit `normal` pointing into the domain.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// A point of the plane [m].
    pub point: [f64; 3],
    /// Normal pointing into the domain (normalised on load).
    pub normal: [f64; 3],
    /// Young's modulus of the wall [Pa]; absent = rigid.
    pub youngs_modulus: Option<f64>,
    /// Poisson's ratio of the wall (with `youngs_modulus`).
    pub poisson_ratio: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Periodic in x between these bounds [m].
    pub periodic_x: Option<[f64; 2]>,
    /// Periodic in y between these bounds [m].
    pub periodic_y: Option<[f64; 2]>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Fluid / outer time step [s]; the DEM step is `step / dem_substeps`.
    pub step: f64,
    /// DEM substeps per outer step; the fluid is sampled once per outer step.
    #[serde(default = "default_substeps")]
    pub dem_substeps: u32,
    /// DEM substeps per coupling interval (default 1: every step). Each moving grain's fluid
    /// forces are evaluated at the interval's first step and held over it, while what changes
    /// within a collision stays exact at every step: the drag's dependence on the grain's own
    /// velocity (implicit, with the held drag coefficient), the added mass's inertia and the
    /// Basset force. At most `dem_substeps`: intervals are counted from each fluid step's
    /// start, so every fluid sample begins one (the step's last interval may be shorter).
    #[serde(default = "default_substeps")]
    pub coupling_substeps: u32,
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

fn default_substeps() -> u32 {
    1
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

    /// The DEM (particle) step [s].
    pub fn dem_step(&self) -> f64 {
        self.time.step / self.time.dem_substeps.max(1) as f64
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
