//! The LES's mean flow over a frozen bed of grains against the rough-wall log law: the docs'
//! near-bed table, one row per candidate of grid, box and kernel.
//!
//! `cargo bench --bench near_bed -- [--end 12] [--from 6] [--only NAME;=NAME] [--perturbation 0.15]
//! [--fluid-step SECONDS] [--seed N] [--column CASE;CASE --damping none;van_driest;cebeci_chang] [--grain-sample centre|surface_mean]
//! [--bed mobile|hex]`
//!
//! With `--column`, the rows are those column cases (`cases/CASE.toml`, a mixing-length column
//! over the same bed) with every grain fixed and one DEM step per fluid step, each with every
//! damping of `--damping` (default: the case's own).
//!
//! Each candidate is `cases/saltation_les_mobile_t2.toml` with every grain fixed (the bed
//! tiled across the span when the box is wider), started from the rough-wall log law over the
//! bed's zero plane and driven to give it the stress rho u*^2, run to `--end` seconds with the
//! mean profiles taken from `--from`. Printed per candidate: the least-squares log law through
//! the levels from 1 D above the zero plane to 0.2 of the depth above it (slope as a multiple of
//! u*, ks as `30 z0`), the rms deviation from the law of ks = 2.5 D, the zero plane where the
//! grains' drag acts (the centroid of the drag the stress profile implies, Jackson 1981), the
//! bulk velocity over the last quarter against the rough-wall law's, and whether it is
//! stationary (its trend over the last quarter within twice the trend's standard error).
//!
//! With `--bed hex`, the rows are `HEX_CANDIDATES` over `cases/saltation_les_hex_t2.toml`'s
//! fixed hexagonal bed, its moving grains left out, in that case's own box (30 x 10 mm, 48 x 16
//! cells; or `tiles` times as wide), compared about its own zero plane (its top less D/4).

use saltus::case::{BottomKind, Case, ClosureKind, DampingKind, FluidFractionKind, InitialKind, LesSpec};
use saltus::fluid::LogLaw;
use saltus::les::stationary::trend;
use saltus::saltation::near_bed::compare_with_log_law;
use saltus::systems::les_flow::LesFlow;
use saltus::systems::run::Simulation;

const CASE: &str = "cases/saltation_les_mobile_t2.toml";
const HEX_CASE: &str = "cases/saltation_les_hex_t2.toml";
/// Grain diameter [m], and the mobile bed's top [m].
const D: f64 = 5.0e-4;
const MOBILE_TOP: f64 = 2.492e-3;

/// The compared bed: its top [m] (its case's `statistics.bed_top`: the top layer's tops).
#[derive(Clone, Copy)]
struct Bed {
    top: f64,
}

impl Bed {
    /// The zero plane the rows compare about, a quarter diameter below the bed's top [m].
    fn zero_plane(self) -> f64 {
        self.top - 0.25 * D
    }
}
/// The comparison law's roughness [m].
const KS: f64 = 2.5 * D;

/// A candidate: its name, kernel width [m] (None: trilinear), span tiles of the 6 mm bed, and
/// z cells with their stretch.
struct Candidate {
    name: &'static str,
    kernel: Option<f64>,
    tiles: usize,
    /// Streamwise tiles of the 16 mm bed (1: the cases' box, one depth long).
    tiles_x: usize,
    z_cells: usize,
    stretch: f64,
    /// Horizontal cells per 0.5 mm (1: the cases' cells, one diameter across).
    refine: usize,
    /// The fixed grains as a rough-wall floor at the zero plane (`bottom = "rough_wall"`)
    /// instead of grains in the flow.
    wall: bool,
    /// Height above the floor [m] where the wall model reads the flow (`wall_model_height`);
    /// None: the first cell's centre.
    wall_height: Option<f64>,
    /// The subgrid closure (the cases': WALE).
    closure: ClosureKind,
    /// The bed's drag work feeds subgrid wakes of one diameter (`wake_length = D`).
    wakes: bool,
    /// The volume-filtered equations with the bed's plane-averaged fluid fraction
    /// (`fluid_fraction = "plane_averaged"`).
    fraction: bool,
    /// The same with each cell's fraction (`fluid_fraction = "resolved"`).
    resolved: bool,
}

/// What a candidate is unless it says otherwise: the cases' 6 mm span, 32 stretched z cells and
/// cells one diameter across, trilinear weights, WALE, grains in the flow.
const BASE: Candidate = Candidate {
    name: "",
    kernel: None,
    tiles: 1,
    tiles_x: 1,
    z_cells: 32,
    stretch: 1.2,
    refine: 1,
    wall: false,
    wall_height: None,
    closure: ClosureKind::Wale,
    wakes: false,
    fraction: false,
    resolved: false,
};

/// The wall model read at 0.1 of the depth above the floor on uniform levels.
const WALL_AT_0_1H: Candidate = Candidate { stretch: 0.0, wall: true, wall_height: Some(1.36e-3), ..BASE };

const CANDIDATES: [Candidate; 31] = [
    Candidate { name: "cases: 3 D cosine, 6 mm span, 32 z (stretch 1.2)", kernel: Some(1.5e-3), ..BASE },
    Candidate { name: "trilinear, 6 mm span", ..BASE },
    Candidate { name: "trilinear, 12 mm span", tiles: 2, ..BASE },
    Candidate { name: "trilinear, 18 mm span", tiles: 3, ..BASE },
    Candidate { name: "3 D cosine, 18 mm span", kernel: Some(1.5e-3), tiles: 3, ..BASE },
    Candidate { name: "trilinear, 18 mm span, 64 z (uniform)", tiles: 3, z_cells: 64, stretch: 0.0, ..BASE },
    Candidate { name: "wall model, 6 mm span, 32 z (stretch 1.2)", kernel: Some(1.5e-3), wall: true, ..BASE },
    Candidate { name: "wall model, 6 mm span, 32 z (uniform)", kernel: Some(1.5e-3), stretch: 0.0, wall: true, ..BASE },
    Candidate {
        name: "wall model, 18 mm span, 32 z (stretch 1.2)",
        kernel: Some(1.5e-3),
        tiles: 3,
        wall: true,
        ..BASE
    },
    Candidate {
        name: "wall model, 12 mm span, 32 z (uniform)",
        kernel: Some(1.5e-3),
        tiles: 2,
        stretch: 0.0,
        wall: true,
        ..BASE
    },
    // The wall model reading the flow in the log layer, 0.1 of the depth above the floor, not
    // in the under-resolved first cell (Kawai & Larsson 2012, Phys. Fluids 24:015105).
    Candidate { name: "wall model at 0.1 h, 6 mm span, 32 z (uniform)", ..WALL_AT_0_1H },
    // The scene of the CI test (tests/near_bed_profile.rs), with `--end 8 --from 3`.
    Candidate { name: "wall model at 0.1 h, 12 mm span, 32 z (uniform)", tiles: 2, ..WALL_AT_0_1H },
    Candidate { name: "wall model at 0.1 h, 18 mm span, 32 z (uniform)", tiles: 3, ..WALL_AT_0_1H },
    Candidate { name: "wall model at 0.1 h, 18 mm span, 64 z (uniform)", tiles: 3, z_cells: 64, ..WALL_AT_0_1H },
    // Over the rough floor the grid's first cells must carry u*^2 by viscosity alone unless
    // the closure mixes there: Smagorinsky's length matched to the law's mixing length
    // (Mason & Thomson 1992), not damped as at a smooth wall.
    Candidate {
        name: "wall model at 0.1 h, Smagorinsky, 18 mm span, 32 z (uniform)",
        tiles: 3,
        closure: ClosureKind::Smagorinsky,
        ..WALL_AT_0_1H
    },
    Candidate {
        name: "wall model at 0.1 h, Smagorinsky, 18 mm span, 64 z (uniform)",
        tiles: 3,
        z_cells: 64,
        closure: ClosureKind::Smagorinsky,
        ..WALL_AT_0_1H
    },
    // Over the wall model the first cells are a buffer layer, whose streaks (about 1000 wall
    // units long) the cases' box (440) holds to its own length; and the outer flow's large
    // motions span several depths.
    Candidate {
        name: "wall model at 0.1 h, 48 mm long, 18 mm span, 32 z (uniform)",
        tiles: 3,
        tiles_x: 3,
        ..WALL_AT_0_1H
    },
    Candidate { name: "wall model at 0.1 h, 36 mm span, 32 z (uniform)", tiles: 6, ..WALL_AT_0_1H },
    Candidate {
        name: "wall model at 0.1 h, 48 mm long, 36 mm span, 32 z (uniform)",
        tiles: 6,
        tiles_x: 3,
        ..WALL_AT_0_1H
    },
    Candidate {
        name: "wall model at 0.2 h, 18 mm span, 32 z (uniform)",
        tiles: 3,
        wall_height: Some(2.72e-3),
        ..WALL_AT_0_1H
    },
    Candidate {
        name: "trilinear, 12 mm span, 0.25 mm cells, 64 z (uniform)",
        tiles: 2,
        z_cells: 64,
        stretch: 0.0,
        refine: 2,
        ..BASE
    },
    // WALE vanishes where the resolved flow is pure shear, as at a wall; Smagorinsky (damped
    // from the floor under the bed, 66 wall units below its top) keeps mixing in the layer
    // whose wakes the grid does not resolve.
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), Smagorinsky",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        closure: ClosureKind::Smagorinsky,
        ..BASE
    },
    // The drag's work on the resolved flow feeds the wakes' subgrid mixing (Shaw & Schumann
    // 1992), which the point-particle bed otherwise lacks.
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), wakes",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        wakes: true,
        ..BASE
    },
    // Sheltering through the fluid fraction: the pores hold less fluid, its continuity and
    // vertical fluxes weighted by the plane-averaged eps (Anderson & Jackson 1967).
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), fluid fraction",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        fraction: true,
        ..BASE
    },
    // The same with the cells across halved (0.25 mm, 6.9 wall units).
    Candidate {
        name: "trilinear, 12 mm span, 0.25 mm cells, 64 z (uniform), fluid fraction",
        tiles: 2,
        z_cells: 64,
        stretch: 0.0,
        refine: 2,
        fraction: true,
        ..BASE
    },
    // The same with the wall layer over the bed's crests resolved to 3.4 wall units.
    Candidate {
        name: "trilinear, 18 mm span, 128 z (uniform), fluid fraction",
        tiles: 3,
        z_cells: 128,
        stretch: 0.0,
        fraction: true,
        ..BASE
    },
    // A box three depths long (48 mm, 1300 wall units): the cases' 16 mm (440 wall units) is
    // shorter than the near-wall streaks (about 1000 wall units, MacDonald et al. 2017 ask for
    // max(3 spans, 1000 wall units)), which a box that short holds to its own length.
    Candidate {
        name: "trilinear, 48 mm long, 18 mm span, 64 z (uniform), fluid fraction",
        tiles: 3,
        tiles_x: 3,
        z_cells: 64,
        stretch: 0.0,
        fraction: true,
        ..BASE
    },
    Candidate {
        name: "trilinear, 48 mm long, 18 mm span, 64 z (uniform)",
        tiles: 3,
        tiles_x: 3,
        z_cells: 64,
        stretch: 0.0,
        ..BASE
    },
    // Over the sheltered bed the roughness is right and the log layer too sheared: whether
    // the subgrid closure carries too little of its stress where the eddies span few cells.
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), fluid fraction, Smagorinsky",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        fraction: true,
        closure: ClosureKind::Smagorinsky,
        ..BASE
    },
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), fluid fraction, wakes",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        fraction: true,
        wakes: true,
        ..BASE
    },
    // The fraction of each cell: the crests stand in open fluid, the pores below sheltered.
    Candidate {
        name: "trilinear, 18 mm span, 64 z (uniform), resolved fraction",
        tiles: 3,
        z_cells: 64,
        stretch: 0.0,
        resolved: true,
        ..BASE
    },
];

/// Over the hex bed, in its case's own box: the case's kernel and grid, trilinear weights, and
/// the wall model read at 0.1 of the depth above the zero plane (`frozen_hex` sets the height).
/// `tiles` widens the box (and the bed) to that many times the case's 10 mm span.
const HEX_CANDIDATES: [Candidate; 5] = [
    Candidate { name: "hex bed: the case's 3 D cosine kernel, 32 z (stretch 1.2)", kernel: Some(1.5e-3), ..BASE },
    Candidate { name: "hex bed: trilinear, 32 z (stretch 1.2)", ..BASE },
    Candidate { name: "hex bed: wall model at 0.1 h, 32 z (uniform)", stretch: 0.0, wall: true, ..BASE },
    Candidate {
        name: "hex bed: the case's 3 D cosine kernel, 30 mm span, 32 z (stretch 1.2)",
        kernel: Some(1.5e-3),
        tiles: 3,
        ..BASE
    },
    Candidate {
        name: "hex bed: wall model at 0.1 h, 30 mm span, 32 z (uniform)",
        tiles: 3,
        stretch: 0.0,
        wall: true,
        ..BASE
    },
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let (mut end, mut from, mut only, mut perturbation) = (12.0, 6.0, None::<Vec<String>>, None::<f64>);
    let (mut fluid_step, mut seed) = (None::<f64>, None::<u64>);
    let (mut columns, mut dampings) = (None::<Vec<String>>, None::<Vec<String>>);
    let mut grain_sample = None::<saltus::case::GrainSample>;
    let mut hex = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next().unwrap_or_else(|| panic!("{a} takes a value"));
        match a.as_str() {
            "--end" => end = v.parse().expect("--end takes seconds"),
            "--from" => from = v.parse().expect("--from takes seconds"),
            "--only" => only = Some(v.split(';').map(str::to_string).collect()),
            "--perturbation" => perturbation = Some(v.parse().expect("--perturbation takes a fraction of U_b")),
            "--fluid-step" => fluid_step = Some(v.parse().expect("--fluid-step takes seconds")),
            // Another realisation: the initial perturbation's seed (`fluid.les.seed`).
            "--seed" => seed = Some(v.parse().expect("--seed takes an integer")),
            "--column" => columns = Some(v.split(';').map(str::to_string).collect()),
            "--damping" => dampings = Some(v.split(';').map(str::to_string).collect()),
            // The grains see the flow's mean over their height span (`fluid.grain_sample`).
            "--grain-sample" => {
                grain_sample = Some(match v.as_str() {
                    "surface_mean" => saltus::case::GrainSample::SurfaceMean,
                    "centre" => saltus::case::GrainSample::Centre,
                    other => panic!("--grain-sample {other}: centre or surface_mean"),
                })
            }
            "--bed" => {
                hex = match v.as_str() {
                    "hex" => true,
                    "mobile" => false,
                    other => panic!("--bed {other}: mobile or hex"),
                }
            }
            other => panic!("unknown argument {other}"),
        }
    }
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).expect("repository root");
    let path = if hex { HEX_CASE } else { CASE };
    let base = Case::load(std::path::Path::new(path)).expect(path);
    // The bed's top as its case states it for the saltation statistics (the mobile bed's as
    // its file was poured).
    let top = base.statistics.as_ref().map_or(MOBILE_TOP, |s| s.bed_top);
    assert!(hex || (top - MOBILE_TOP).abs() < 1e-9, "{CASE}: statistics.bed_top {top} m, not the poured bed's");
    let bed = Bed { top };
    println!(
        "zero plane {:.3} mm (bed top - D/4), ks = 2.5 D, profiles from {from} s to {end} s\n",
        bed.zero_plane() * 1e3
    );
    println!(
        "| candidate | levels | slope / u* | fitted ks / D | rms vs ks = 2.5 D | drag's zero plane [mm] | about it: slope / u*, ks / D, rms | U_b [m/s] | rough-wall U_b | stationary | wall s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    // `--only NAME` picks every candidate whose name holds NAME; `=NAME` the one named so.
    let picked = |c: &Candidate, n: &str| n.strip_prefix('=').map_or(c.name.contains(n), |exact| c.name == exact);
    let mut rows: Vec<(String, Case, bool)> = Vec::new();
    if let Some(columns) = &columns {
        for name in columns {
            let path = format!("cases/{name}.toml");
            let column = Case::load(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"));
            let own = vec![String::new()];
            for d in dampings.as_ref().unwrap_or(&own) {
                let case = frozen_column(&column, bed, d, end, from);
                rows.push((
                    format!("{name}{}", if d.is_empty() { String::new() } else { format!(", {d}") }),
                    case,
                    false,
                ));
            }
        }
    } else if hex {
        for c in HEX_CANDIDATES.iter().filter(|c| only.as_ref().is_none_or(|o| o.iter().any(|n| picked(c, n)))) {
            rows.push((c.name.to_string(), frozen_hex(&base, bed, c, end, from), c.wall));
        }
    } else {
        for c in CANDIDATES.iter().filter(|c| only.as_ref().is_none_or(|o| o.iter().any(|n| picked(c, n)))) {
            rows.push((c.name.to_string(), frozen(&base, bed, c, end, from), c.wall));
        }
    }
    for (name, mut case, wall_floor) in rows {
        if let Some(dt) = fluid_step {
            case.time.step = dt;
        }
        if let (Some(p), Some(les)) = (perturbation, case.fluid.les.as_mut()) {
            les.perturbation = p;
        }
        if let (Some(n), Some(les)) = (seed, case.fluid.les.as_mut()) {
            les.seed = n;
        }
        if grain_sample.is_some() {
            case.fluid.grain_sample = grain_sample;
        }
        let les = case.fluid.les.clone().expect("a resolved flow");
        let began = std::time::Instant::now();
        let mut sim = Simulation::new(&case, None).unwrap_or_else(|e| panic!("{}: {e}", name));
        let mut bulk = Vec::new();
        while sim.clock().time < end - 1e-9 {
            if let Some(f) = sim.step_once() {
                panic!("{}: {f:?}", name);
            }
            bulk.push((sim.clock().time, sim.world().resource::<LesFlow>().flow.bulk_velocity()));
        }
        let wall = began.elapsed().as_secs_f64();
        let lf = sim.world().resource::<LesFlow>();
        let averaged = lf.flow.fluid_fraction().or(lf.flow.resolved_fraction().map(|r| &r.plane_averaged));
        if let Some(r) = lf.flow.resolved_fraction() {
            let w = &lf.flow.pressure_work;
            eprintln!(
                "{}: the last pressure solve took {} iterations to a relative residual {:.1e}; cells' fractions from {:.3}",
                name,
                w.iterations,
                w.relative_residual,
                r.centres.iter().cloned().fold(1.0, f64::min)
            );
        }
        if let Some(e) = averaged {
            let g = &lf.flow.grid;
            let levels: Vec<String> = (0..g.n[2])
                .filter(|&k| e.centres[k] < 1.0)
                .map(|k| format!("{:.2} mm {:.3}", g.z_centre(k) * 1e3, e.centres[k]))
                .collect();
            eprintln!("{}: fluid fraction at the levels {}", name, levels.join(", "));
        }
        // The first sample of each whole second, whatever the fluid step.
        let mut second = -1i64;
        let history: Vec<String> = bulk
            .iter()
            .filter(|(t, _)| {
                let s = (t + 1e-9).floor() as i64;
                std::mem::replace(&mut second, s) != s
            })
            .map(|(t, u)| format!("{t:.0} s {u:.3}"))
            .collect();
        eprintln!("{}: bulk velocity [m/s] {}", name, history.join(", "));
        let m = lf.statistics.means(&lf.flow).expect("profiles sampled");
        let u_star = les.friction_velocity.expect("driven by u*");
        let h = les.size[2];
        let nu = case.fluid.nu();
        // Which part of the stress the fit range's levels carry: resolved, subgrid, viscous,
        // as shares of the total stress rho u*^2 (1 - (z - z0) / (h - z0)) the driving implies.
        let partition: Vec<String> = (1..m.z.len() - 1)
            .filter(|&k| {
                m.z[k] > bed.zero_plane() + 0.5 * D && m.z[k] < bed.zero_plane() + 0.3 * (h - bed.zero_plane())
            })
            .map(|k| {
                let dudz = (m.u[k + 1] - m.u[k - 1]) / (m.z[k + 1] - m.z[k - 1]);
                let total = u_star * u_star * (1.0 - (m.z[k] - bed.zero_plane()) / (h - bed.zero_plane()));
                format!(
                    "{:.2} D: {:.2} / {:.2} / {:.2}",
                    (m.z[k] - bed.zero_plane()) / D,
                    -m.uw[k] / total,
                    m.nu_t[k] * dudz / total,
                    nu * dudz / total
                )
            })
            .collect();
        eprintln!("{}: stress resolved / subgrid / viscous of the total {}", name, partition.join(", "));
        let range = [D, 0.2 * (h - bed.zero_plane())];
        let fit = compare_with_log_law(&m.z, &m.u, bed.zero_plane(), range, u_star, KS, nu).expect("levels in range");
        // Over the wall model no grain's drag is in the flow: the zero plane is the floor's.
        let drag_plane = if wall_floor {
            bed.zero_plane()
        } else {
            let n = lf.flow.grid.n[2];
            let eps = averaged.map_or((vec![1.0; n], vec![1.0; n + 1]), |e| (e.centres.clone(), e.faces.clone()));
            drag_centroid(bed, &m.z, &m.u, &m.uw, &m.nu_t, nu, u_star * u_star / (h - bed.zero_plane()), &eps)
        };
        let floor = lf.flow.grid.floor();
        // The same fit about the zero plane where the drag acts (Jackson 1981).
        let own = compare_with_log_law(&m.z, &m.u, drag_plane, [D, 0.2 * (h - drag_plane)], u_star, KS, nu)
            .expect("levels in range");
        let last: Vec<(f64, f64)> = bulk.iter().copied().filter(|(t, _)| *t >= end - 0.25 * (end - from)).collect();
        // The bulk velocity's samples are correlated over about h / u*.
        let t = trend(&last, h / u_star).expect("samples in the last quarter");
        let (mean, trend, trend_se) = (t.mean, t.change, t.change_error);
        println!(
            "| {} | {} | {:.3} | {:.2} | {:.1} % | {:.3} | {:.3}, {:.2}, {:.1} % | {mean:.4} | {:.4} | {} ({:+.1e} ± {:.1e} m/s over the quarter) | {wall:.0} |",
            name,
            fit.levels,
            fit.fitted_friction_velocity / u_star,
            fit.fitted_roughness / D,
            100.0 * fit.rms_deviation,
            drag_plane * 1e3,
            own.fitted_friction_velocity / u_star,
            own.fitted_roughness / D,
            100.0 * own.rms_deviation,
            rough_wall_bulk(bed, u_star, nu, floor, h),
            if t.stationary() { "yes" } else { "no" },
            trend,
            trend_se,
        );
    }
}

/// The column case with every grain fixed, one DEM step per fluid step (nothing moves to
/// resolve), and the damping `damping` (empty: its own).
fn frozen_column(column: &Case, bed: Bed, damping: &str, end: f64, from: f64) -> Case {
    let mut case = column.bed_alone();
    case.time.coupling_substeps = 1;
    case.time.end = end;
    case.contacts.as_mut().expect("a bed's contacts").allow_large_step = true;
    let les = case.fluid.les.as_mut().expect("a resolved flow");
    // The rows compare about the first poured bed's zero plane and top (the constants above).
    assert!(
        les.zero_plane.is_some_and(|z| (z - bed.zero_plane()).abs() < 1e-9),
        "--column {}: its zero plane {:?} m is not the bed's {} m this bench compares about",
        column.name,
        les.zero_plane,
        bed.zero_plane()
    );
    les.damping = match damping {
        "" => les.damping,
        "none" => DampingKind::None,
        "van_driest" => DampingKind::VanDriest,
        "cebeci_chang" => DampingKind::CebeciChang,
        other => panic!("--damping {other}: one of none, van_driest, cebeci_chang"),
    };
    les.statistics_from = from;
    les.save = None;
    les.profiles = None;
    case
}

/// The candidate's frozen-bed flow case.
fn frozen(base: &Case, bed: Bed, c: &Candidate, end: f64, from: f64) -> Case {
    let mut case = base.clone();
    case.name = format!("near_bed_{}", c.tiles);
    case.statistics = None;
    let span = base.domain.periodic_y.expect("periodic in y")[1];
    let length = base.domain.periodic_x.expect("periodic in x")[1];
    let poured = std::mem::take(&mut case.particles.loaded_bed);
    for tx in 0..c.tiles_x {
        for t in 0..c.tiles {
            for g in &poured {
                let mut g = g.clone();
                g.position[0] += tx as f64 * length;
                g.position[1] += t as f64 * span;
                g.fixed = true;
                case.particles.loaded_bed.push(g);
            }
        }
    }
    case.domain.periodic_x = Some([0.0, length * c.tiles_x as f64]);
    case.domain.periodic_y = Some([0.0, span * c.tiles as f64]);
    // The bed's drag is explicit over a fluid step: a cell's fluid relaxes toward rest at about
    // beta / (rho eps V_cell) per second (beta the drag per unit slip, eps the fluid fraction),
    // 1.5e3 /s in 0.25 mm cells of a sheltered bed, which 2 ms steps overshoot (a relaxation
    // number above 2): those take 1 ms.
    case.time.step = if c.refine > 1 && c.fraction { 1.0e-3 } else { 2.0e-3 };
    case.time.dem_substeps = 1;
    case.time.coupling_substeps = 1;
    case.time.end = end;
    let les: &mut LesSpec = case.fluid.les.as_mut().expect("a resolved flow");
    les.size[0] = length * c.tiles_x as f64;
    les.size[1] = span * c.tiles as f64;
    les.cells[0] *= c.tiles_x * c.refine;
    les.cells[1] *= c.tiles * c.refine;
    les.cells[2] = c.z_cells;
    les.stretch = c.stretch;
    les.kernel_width = c.kernel;
    les.closure = c.closure;
    les.wake_length = c.wakes.then_some(D);
    if c.fraction {
        les.fluid_fraction = FluidFractionKind::PlaneAveraged;
    }
    if c.resolved {
        les.fluid_fraction = FluidFractionKind::Resolved;
    }
    les.initial = InitialKind::RoughWall;
    les.zero_plane = Some(bed.zero_plane());
    les.roughness = Some(KS);
    if c.wall {
        les.bottom = BottomKind::RoughWall;
        les.wall_model_height = c.wall_height;
    }
    les.statistics_from = from;
    les.save = None;
    les.profiles = None;
    case
}

/// The hex-bed candidate's frozen-bed flow case: the case's fixed bed alone, in its own box.
fn frozen_hex(base: &Case, bed: Bed, c: &Candidate, end: f64, from: f64) -> Case {
    assert!(c.tiles_x == 1 && c.refine == 1, "{}: the hex bed in its case's length and cells", c.name);
    let mut case = base.bed_alone();
    let span = base.domain.periodic_y.expect("periodic in y")[1] * c.tiles as f64;
    case.domain.periodic_y = Some([0.0, span]);
    case.particles.hex_bed.as_mut().expect("a hexagonal bed").extent[1] = span;
    case.name = "near_bed_hex".into();
    case.time.step = 2.0e-3;
    case.time.coupling_substeps = 1;
    case.time.end = end;
    let les: &mut LesSpec = case.fluid.les.as_mut().expect("a resolved flow");
    let h = les.size[2];
    les.size[1] = span;
    les.cells[1] *= c.tiles;
    les.cells[2] = c.z_cells;
    les.stretch = c.stretch;
    les.kernel_width = c.kernel;
    les.closure = c.closure;
    les.initial = InitialKind::RoughWall;
    les.zero_plane = Some(bed.zero_plane());
    les.roughness = Some(KS);
    if c.wall {
        les.bottom = BottomKind::RoughWall;
        les.wall_model_height = Some(0.1 * (h - bed.zero_plane()));
    }
    les.statistics_from = from;
    les.save = None;
    les.profiles = None;
    case
}

/// Height [m] at which the grains' drag acts: the centroid of the drag density that the mean
/// momentum balance gives, `f = eps G + d (eps tau) / dz` with `tau = -<u'w'> + (nu + nu_t)
/// dU/dz`, `G` the driving [m/s^2] and `eps` the fluid fraction at the levels and faces (`eps.0`,
/// `eps.1`; ones without one), over the levels below 1.5 D above the bed top (where the stress
/// has reached its outer value).
#[allow(clippy::too_many_arguments)]
fn drag_centroid(
    bed: Bed,
    z: &[f64],
    u: &[f64],
    uw: &[f64],
    nu_t: &[f64],
    nu: f64,
    g: f64,
    eps: &(Vec<f64>, Vec<f64>),
) -> f64 {
    let n = z.len();
    let face = |k: usize| 0.5 * (z[k] + z[k + 1]);
    // Between levels k and k + 1 lies the grid's face k + 1.
    let tau = |k: usize| {
        eps.1[k + 1]
            * (-0.5 * (uw[k] + uw[k + 1])
                + (nu + 0.5 * (nu_t[k] + nu_t[k + 1])) * (u[k + 1] - u[k]) / (z[k + 1] - z[k]))
    };
    let (mut moment, mut total) = (0.0, 0.0);
    for k in 1..n - 1 {
        if z[k] > bed.top + 1.5 * D {
            break;
        }
        let dz = face(k) - face(k - 1);
        let f = (eps.0[k] * g + (tau(k) - tau(k - 1)) / dz) * dz;
        moment += z[k] * f;
        total += f;
    }
    moment / total
}

/// The rough-wall law's bulk velocity [m/s] over the channel from its floor to `h` (zero in
/// the bed below the zero plane), as the LES reports it.
fn rough_wall_bulk(bed: Bed, u_star: f64, nu: f64, floor: f64, h: f64) -> f64 {
    LogLaw::rough_wall(u_star, KS, bed.zero_plane(), nu).mean_over(floor - bed.zero_plane(), h - bed.zero_plane())
}
