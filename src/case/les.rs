//! The `[fluid.les]` table: a resolved turbulent channel flow. Units SI; its keys, their
//! reference rows (docs/guide/case-files.md) and their checks.

use super::checks::Checks;
use super::domain::DomainSpec;
use super::key::Key;
use saltus_kernels::les::channel::{ADVECTIVE_LIMIT, DIFFUSIVE_LIMIT};
use serde::Deserialize;

/// The reference rows of `[fluid.les]`.
#[rustfmt::skip]
pub(super) const KEYS: &[Key] = &[
    Key { name: "`[fluid.les]`", unit: "", default: "required for `les`", allowed: "", meaning: "resolved channel flow on a staggered grid, x and y periodic, bed wall at z = 0" },
    Key { name: "`fluid.les.cells`", unit: "–", default: "required", allowed: "x, y: 1 to 1024; z: 2 to 1024", meaning: "cells along x, y, z" },
    Key { name: "`fluid.les.size`", unit: "m", default: "required", allowed: "> 0", meaning: "periodic lengths in x, y; height in z" },
    Key { name: "`fluid.les.stretch`", unit: "–", default: "`0`", allowed: "0 to 5", meaning: "tanh clustering of z faces toward both walls (0 = uniform)" },
    Key { name: "`fluid.les.top`", unit: "–", default: r#"`"free_slip"`"#, allowed: r#"`"free_slip"`, `"no_slip"`"#, meaning: "open channel (rigid lid) or closed channel" },
    Key { name: "`fluid.les.bottom`", unit: "–", default: r#"`"no_slip"`"#, allowed: r#"`"no_slip"`, `"rough_wall"`"#, meaning: "a resting wall at z = 0 (the flow feels every grain), or the floor at `zero_plane` carrying the rough-wall law of `roughness` under the velocity at `wall_model_height` (the fixed grains leave the coupling); see docs/validation/near-bed-flow.md for what it gives on the saltation grids" },
    Key { name: "`fluid.les.wall_model_height`", unit: "m", default: "the first cell's centre", allowed: r#"> 0 to half the height above the floor; with `bottom = "rough_wall"`"#, meaning: "height above the floor whose level's velocity the floor's law reads (the level whose centre lies nearest): in the log layer, a few cells up (Kawai & Larsson 2012), the law no longer reads the under-resolved first cell" },
    Key { name: "`fluid.les.friction_velocity`", unit: "m/s", default: "one of the two", allowed: "> 0", meaning: "drive by the mean pressure gradient rho u*²/h (h: height above the zero plane, or half-height when closed)" },
    Key { name: "`fluid.les.bulk_velocity`", unit: "m/s", default: "one of the two", allowed: "> 0", meaning: "drive by holding the bulk velocity" },
    Key { name: "`fluid.les.zero_plane`", unit: "m", default: "absent (the wall at z = 0)", allowed: "0 to half the height; open channels", meaning: "a bed's zero plane: the gradient rho u*²/(h − zero_plane) gives it the stress rho u*²" },
    Key { name: "`fluid.les.roughness`", unit: "m", default: "absent", allowed: "0 to half the height", meaning: r#"the bed's equivalent sand roughness ks, for `initial = "rough_wall"`, `bottom = "rough_wall"` and `damping = "cebeci_chang"` (> 0 there)"# },
    Key { name: "`fluid.les.closure`", unit: "–", default: r#"`"wale"`"#, allowed: r#"`"wale"`, `"smagorinsky"`, `"mixing_length"`, `"none"`"#, meaning: "subgrid model (`none`: DNS); `mixing_length`: Prandtl's length grown through the grains' plane-averaged solid fraction (Li & Sawamoto 1995), for a column of 1 x 1 cells across (the flow averaged over the bed: no eddies resolved)" },
    Key { name: "`fluid.les.packing`", unit: "–", default: r#"required with `closure = "mixing_length"`"#, allowed: "0.3 to 0.74", meaning: "the packing fraction of the bed at rest: the mixing length grows where a level's solid fraction falls below it" },
    Key { name: "`fluid.les.damping`", unit: "–", default: r#"`"none"`"#, allowed: r#"`"none"`, `"van_driest"`, `"cebeci_chang"`; with `closure = "mixing_length"` and `friction_velocity` (`cebeci_chang`: and `roughness`)"#, meaning: "the mixing length damped near the bed, `1 - exp(-(y+ + Δy+)/26)` over the grains' own zero plane in the driving's wall units: `van_driest` as near a smooth wall (Δy+ = 0, van Driest 1956), `cebeci_chang` with the damping's wall shifted down by Cebeci & Chang's (1978) fit of Nikuradse's sand, `Δy+ = 0.9 (sqrt(ks+) - ks+ exp(-ks+/6))` of `roughness` (the smooth-rough transition, u* D / nu < 70); `none`: fully rough; see docs/validation/mobile-bed-family.md" },
    Key { name: "`fluid.les.closure_constant`", unit: "–", default: "`0.325` (WALE), `0.1` (Smagorinsky)", allowed: "1e-6 to 1", meaning: "C_w or C_s" },
    Key { name: "`fluid.les.wake_length`", unit: "m", default: "absent (off)", allowed: "> 0 to half the height; two-way coupling", meaning: "the grains' drag work feeds subgrid wakes of this size (the grain diameter): eddy viscosity C_k l (P l / C_eps)^(1/3), Deardorff's constants (Shaw & Schumann 1992); see docs/validation/near-bed-flow.md" },
    Key { name: "`fluid.les.fluid_fraction`", unit: "–", default: r#"`"none"`"#, allowed: r#"`"none"`, `"plane_averaged"`, `"resolved"`; not with `bottom = "rough_wall"`"#, meaning: "`plane_averaged`: the volume-filtered equations (continuity div(eps u) = 0, the momentum's vertical fluxes weighted by eps, the grains' reaction per unit fluid mass) with the fixed grains' fluid fraction averaged over each plane; `resolved`: the same with each cell's fraction and every flux weighted, the pressure by a conjugate gradient (one process only); see docs/validation/near-bed-flow.md" },
    Key { name: "`fluid.les.cfl`", unit: "–", default: "`0.9`", allowed: "0 < cfl <= 1", meaning: "Courant number relative to the RK3 limits (advective sqrt 3, diffusive 1.65); the flow takes as many steps per fluid step as it needs" },
    Key { name: "`fluid.les.coupling`", unit: "–", default: r#"`"one_way"`"#, allowed: r#"`"one_way"`, `"two_way"`"#, meaning: "whether the grains' drag, lift, added mass and Basset forces return to the flow" },
    Key { name: "`fluid.les.kernel_width`", unit: "m", default: "absent = trilinear", allowed: "2 largest cells to half the box", meaning: "smoothing kernel at the grains (about 3 D)" },
    Key { name: "`fluid.les.initial`", unit: "–", default: r#"`"perturbed"`"#, allowed: r#"`"perturbed"`, `"rough_wall"`, `"laminar"`, `"rest"`"#, meaning: "start field: Reichardt mean + streaks + noise (trips turbulence), the rough-wall log law over `zero_plane` with `roughness` + the same streaks and noise, laminar profile, or rest" },
    Key { name: "`fluid.les.perturbation`, `.seed`", unit: "–, –", default: "`0.1`, `0`", allowed: "0 to 1, u64", meaning: "amplitude relative to the bulk velocity; seed of the noise" },
    Key { name: "`fluid.les.load`, `.save`", unit: "–", default: "none", allowed: "file paths", meaning: "start from a saved field (its grid must match) / save the final field" },
    Key { name: "`fluid.les.profiles`", unit: "–", default: "none", allowed: "file path", meaning: "time- and plane-averaged profiles (CSV) written at the end" },
    Key { name: "`fluid.les.statistics_from`", unit: "s", default: "`0`", allowed: ">= 0", meaning: "start of the averaging" },
    Key { name: "`fluid.les.slice_height`", unit: "m", default: "a tenth of the height", allowed: "0 to the height", meaning: "level of the wall-parallel velocity slice in the MCAP" },
    Key { name: "`fluid.les.field_interval`", unit: "s", default: "absent (slices only)", allowed: "> 0", meaning: "interval of the whole field's frames in the MCAP (`/fluid/field`, `/fluid/field/voxels`)" },
    Key { name: "`fluid.les.threads`", unit: "–", default: "`0` (all cores)", allowed: "0 to 256", meaning: "solver threads; results are bit-identical for any count" },
];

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

/// Whether the fluid equations carry the bed's fluid fraction.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FluidFractionKind {
    /// The fluid fills every cell; the grains are points in it.
    #[default]
    None,
    /// The fixed grains' fluid fraction, averaged over each horizontal plane, in the
    /// volume-filtered equations (`saltus_kernels::les::fluid_fraction`).
    PlaneAveraged,
    /// The fixed grains' fluid fraction of each cell, in the volume-filtered equations with
    /// every flux weighted and the pressure solved by a preconditioned conjugate gradient
    /// (`saltus_kernels::les::resolved_fraction`).
    Resolved,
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
    /// Prandtl's mixing length through the grains' solid fraction (a column, no eddies).
    MixingLength,
}

/// Whether the mixing length is damped near the bed.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DampingKind {
    /// Prandtl's length as it grows through the grains: a fully rough bed.
    #[default]
    None,
    /// Van Driest's damping in the driving's wall units over the grains' zero plane.
    VanDriest,
    /// The same with its wall shifted down under the sand roughness `roughness` (Cebeci &
    /// Chang 1978, fitted to Nikuradse's sand).
    CebeciChang,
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
    /// Height above the floor [m] whose level's velocity a rough-wall floor's law reads (the
    /// level whose centre lies nearest); absent: the first level's.
    pub wall_model_height: Option<f64>,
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
    /// The packing fraction of the bed at rest [-], for `closure = "mixing_length"`.
    pub packing: Option<f64>,
    /// Whether that mixing length is damped near the bed (van Driest 1956).
    #[serde(default)]
    pub damping: DampingKind,
    /// Size of the grains' wakes [m] (their diameter): the work of the grains' drag on the
    /// flow feeds subgrid mixing of that size (Shaw & Schumann 1992); absent: it does not.
    pub wake_length: Option<f64>,
    /// Whether the fluid equations carry the fixed grains' fluid fraction.
    #[serde(default)]
    pub fluid_fraction: FluidFractionKind,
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

    /// The grid the flow is built on: over a rough-wall floor it stands on the zero plane.
    pub fn grid(&self) -> saltus_kernels::les::Grid {
        let floor = self.floor();
        saltus_kernels::les::Grid::channel_above(
            floor,
            self.cells,
            [self.size[0], self.size[1], self.size[2] - floor],
            self.stretch,
        )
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

/// Checks of the `[fluid.les]` table: every value in range, the driving given once, the
/// smoothing kernel resolved by the grid, and a field to load matching the grid.
pub(super) fn les_checks(c: &mut Checks, les: &LesSpec, domain: &DomainSpec) {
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
    if let Some(hm) = les.wall_model_height {
        if les.bed_is_wall() {
            let above = les.size[2] - les.floor();
            c.within(
                key("wall_model_height"),
                hm,
                f64::MIN_POSITIVE,
                0.5 * above,
                &format!("[m] (> 0, at most half the {above:.4e} m above the floor)"),
            );
        } else {
            c.fail(
                key("wall_model_height"),
                hm,
                "absent unless fluid.les.bottom = \"rough_wall\" (the height where the floor's law reads the flow)",
            );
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
    match (les.closure, les.packing) {
        (ClosureKind::MixingLength, None) => {
            c.fail(key("packing"), "missing", "given with closure = \"mixing_length\" (the bed's packing fraction)")
        }
        (ClosureKind::MixingLength, Some(p)) => c.within(key("packing"), p, 0.3, 0.74, "(a bed's packing fraction)"),
        (_, Some(p)) => c.fail(key("packing"), p, "absent unless closure = \"mixing_length\""),
        (_, None) => {}
    }
    if les.damping != DampingKind::None {
        let name = if les.damping == DampingKind::VanDriest { "\"van_driest\"" } else { "\"cebeci_chang\"" };
        if les.closure != ClosureKind::MixingLength {
            c.fail(key("damping"), name, "given with closure = \"mixing_length\" (the LES closures damp their own)");
        } else if les.friction_velocity.is_none() {
            c.fail(key("damping"), name, "given with fluid.les.friction_velocity [m/s] (its wall units)");
        } else if les.damping == DampingKind::CebeciChang && les.roughness.is_none_or(|ks| ks <= 0.0) {
            c.fail(key("damping"), name, "given with fluid.les.roughness [m] > 0 (the sand's ks)");
        }
    }
    if let Some(k) = les.closure_constant {
        if matches!(les.closure, ClosureKind::None | ClosureKind::MixingLength) {
            c.fail(key("closure_constant"), k, "absent with closure = \"none\" or \"mixing_length\"");
        } else {
            c.within(key("closure_constant"), k, 1e-6, 1.0, "(C_s or C_w, dimensionless)");
        }
    }
    if let Some(l) = les.wake_length {
        if les.coupling != CouplingKind::TwoWay {
            c.fail(
                key("wake_length"),
                l,
                "absent unless fluid.les.coupling = \"two_way\" (the wakes are fed by the grains' reaction)",
            );
        } else {
            c.within(
                key("wake_length"),
                l,
                f64::MIN_POSITIVE,
                0.5 * les.size[2],
                "[m] (the grain diameter; at most half the height)",
            );
        }
    }
    if les.fluid_fraction != FluidFractionKind::None && les.bed_is_wall() {
        c.fail(
            key("fluid_fraction"),
            if les.fluid_fraction == FluidFractionKind::Resolved { "\"resolved\"" } else { "\"plane_averaged\"" },
            "\"none\" with bottom = \"rough_wall\" (the fixed grains are the floor there, not in the flow)",
        );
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
        let g = saltus_kernels::les::Grid::channel(les.cells, les.size, les.stretch);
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
    for (axis, bounds, length) in [("x", domain.periodic_x, les.size[0]), ("y", domain.periodic_y, les.size[1])] {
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
        match saltus_kernels::les::restart::load(std::path::Path::new(path)) {
            Err(e) => c.fail(key("load"), path, &format!("a field saved by fluid.les.save ({e})")),
            Ok(snap) => {
                let g = les.grid();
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
