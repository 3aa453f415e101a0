//! The `[fluid.les]` table: a resolved turbulent channel flow. Units SI; defaults and ranges are
//! in the case-file reference (docs/guide/case-files.md) and checked by [`super::validate`].

use serde::Deserialize;

/// Condition at the top of the channel.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TopKind {
    /// Open channel: a rigid free-slip lid (the free surface).
    #[default]
    FreeSlip,
    /// Closed channel: a second resting wall (validation against MKM).
    NoSlip,
}

/// Condition at the bottom of the channel.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BottomKind {
    /// A resting wall at z = 0: a smooth wall, or the floor under a bed of grains whose drag
    /// the flow feels grain by grain (fixed and loose).
    #[default]
    NoSlip,
    /// The bed's zero plane (`zero_plane`) as the channel's floor, carrying the stress of the
    /// rough-wall law of `roughness` under the first cell's velocity (an equilibrium wall
    /// model, Schumann 1975): the fixed grains are that wall and leave the coupling; the loose
    /// ones feel the flow above it and return their reactions two-way.
    RoughWall,
}

/// Subgrid closure.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ClosureKind {
    /// No model (DNS).
    None,
    /// Smagorinsky with van Driest damping.
    Smagorinsky,
    /// Nicoud & Ducros WALE.
    #[default]
    Wale,
}

/// Whether the grains act back on the flow.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CouplingKind {
    /// The flow carries the grains and does not feel them.
    #[default]
    OneWay,
    /// The grains' drag, lift, added-mass and Basset forces return to the flow as a momentum source.
    TwoWay,
}

/// Initial field.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InitialKind {
    /// Fluid at rest.
    Rest,
    /// The laminar profile of the driving (parabolic).
    Laminar,
    /// A turbulent mean profile (Reichardt) with streaks and seeded noise that trip transition.
    #[default]
    Perturbed,
    /// The rough-wall log law `U = (u*/kappa) ln(1 + y/z0)` over the bed's zero plane
    /// (`zero_plane`, `roughness`), zero below it, with the same streaks and noise: a start
    /// consistent with a bed of grains, whose flow is otherwise some 25 % too fast and takes
    /// many `h U_b / u*^2` to slow.
    RoughWall,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LesSpec {
    /// Cells along x, y, z.
    pub cells: [usize; 3],
    /// Domain size [m]: periodic lengths in x and y, height in z (from z = 0, the bed wall).
    pub size: [f64; 3],
    /// Strength of the tanh clustering of z faces toward the walls (0 = uniform).
    #[serde(default)]
    pub stretch: f64,
    #[serde(default)]
    pub top: TopKind,
    #[serde(default)]
    pub bottom: BottomKind,
    /// Drive by the mean pressure gradient `u*^2 / h` of this friction velocity [m/s]
    /// (h = height for an open channel, half-height for a closed one).
    pub friction_velocity: Option<f64>,
    /// Drive by holding this bulk velocity [m/s].
    pub bulk_velocity: Option<f64>,
    /// Height of a bed's zero plane above z = 0 [m]: the driving `rho u*^2 / (h - zero_plane)`
    /// then gives the bed the stress `rho u*^2` at its zero plane (the fluid above carries the
    /// gradient; the bed's pores carry their own to the grains below), and `initial =
    /// "rough_wall"` starts the log law there. Absent: the wall at z = 0 is the bed.
    pub zero_plane: Option<f64>,
    /// Equivalent sand roughness ks of the bed [m], for `initial = "rough_wall"` and
    /// `bottom = "rough_wall"`.
    pub roughness: Option<f64>,
    #[serde(default)]
    pub closure: ClosureKind,
    /// C_s (Smagorinsky) or C_w (WALE); default 0.1 or 0.325.
    pub closure_constant: Option<f64>,
    /// Courant number relative to the RK3 stability limits, in (0, 1].
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Width of the smoothing kernel at the grains [m] (about 3 D); absent = trilinear.
    pub kernel_width: Option<f64>,
    #[serde(default)]
    pub coupling: CouplingKind,
    #[serde(default)]
    pub initial: InitialKind,
    /// Amplitude of the initial perturbation relative to the bulk velocity.
    #[serde(default = "default_perturbation")]
    pub perturbation: f64,
    /// Seed of the initial noise.
    #[serde(default)]
    pub seed: u64,
    /// Start from a field saved by an earlier run (`save`), instead of `initial`.
    pub load: Option<String>,
    /// Save the final field here.
    pub save: Option<String>,
    /// Write time- and plane-averaged profiles to this CSV at the end.
    pub profiles: Option<String>,
    /// Height of the wall-parallel velocity slice in the output [m]; default a tenth of the height.
    pub slice_height: Option<f64>,
    /// Threads of the flow solver; 0 = every available core. Results do not depend on it.
    #[serde(default)]
    pub threads: usize,
    /// Time from which the profiles are averaged [s].
    #[serde(default)]
    pub statistics_from: f64,
    /// Interval of the whole field's frames in the output (cell-centre velocity and pressure,
    /// `/fluid/field` and `/fluid/field/voxels`) [s]; absent = slices only.
    pub field_interval: Option<f64>,
}

fn default_cfl() -> f64 {
    0.9
}
fn default_perturbation() -> f64 {
    0.1
}

/// Default height of the output's wall-parallel slice, as a fraction of the channel height:
/// inside the log layer of the open channels these cases run.
pub const SLICE_HEIGHT_OF_DEPTH: f64 = 0.1;

impl LesSpec {
    /// Height of the wall-parallel velocity slice in the output [m].
    pub fn slice_height(&self) -> f64 {
        self.slice_height.unwrap_or(SLICE_HEIGHT_OF_DEPTH * self.size[2])
    }

    /// Whether the bed's fixed grains are the channel's floor (`bottom = "rough_wall"`) rather
    /// than grains in the flow.
    pub fn bed_is_wall(&self) -> bool {
        self.bottom == BottomKind::RoughWall
    }

    /// Height of the channel's floor [m]: the zero plane over a rough-wall bottom, else 0.
    pub fn floor(&self) -> f64 {
        if self.bed_is_wall() { self.zero_plane.unwrap_or(0.0) } else { 0.0 }
    }

    /// Height over which the driving pressure gradient balances the wall shear [m]: from the
    /// bed's zero plane (or the wall) to the free surface, or half a closed channel.
    pub fn shear_height(&self) -> f64 {
        match self.top {
            TopKind::FreeSlip => self.size[2] - self.zero_plane.unwrap_or(0.0),
            TopKind::NoSlip => 0.5 * self.size[2],
        }
    }
}
