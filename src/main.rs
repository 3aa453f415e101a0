//! The `saltus` command line.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use saltus::case::{Case, CaseError, DEFAULT_CASE, DEFAULT_CASE_ORIGIN};
use saltus::systems::resources::FaultKind;
use saltus::systems::run::{RunError, Simulation};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Instant;

mod check;
mod tradeoff;

/// Exit code for a refused case or command line.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a run that went unstable.
const EXIT_UNSTABLE: u8 = 3;

/// Set by the SIGINT / SIGTERM handler; the run stops at the end of the current step.
static STOP: AtomicBool = AtomicBool::new(false);
/// The signal that set [`STOP`].
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    // Only atomic stores: all that is safe in a signal handler.
    SIGNAL.store(signal, Ordering::Relaxed);
    STOP.store(true, Ordering::Relaxed);
}

/// Routes SIGINT and SIGTERM to [`on_signal`], so that an interrupted run closes its output
/// (MCAP summary and index, statistics) and exits with 128 + the signal number (130, 143).
fn stop_on_signals() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: `on_signal` only stores to atomics, which is async-signal-safe; `signal` is given
    // a valid handler for signals that may be caught.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

#[derive(Parser)]
#[command(name = "saltus", version, about = "LES-DEM simulator of sediment transport")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case and record trajectories to MCAP.
    Run {
        /// Case file (TOML). Without it, the embedded default case (cases/saltation_demo.toml).
        case: Option<PathBuf>,
        /// Output MCAP file; overrides the case's output.path.
        #[arg(long)]
        out: Option<PathBuf>,
        /// End time [s]; overrides the case's time.end (validated as it is).
        #[arg(long)]
        end: Option<f64>,
        /// Write a restartable snapshot of the whole simulation every T seconds of simulated
        /// time, at fluid-step boundaries, to <output stem>.snapshot (replaced atomically).
        #[arg(long, value_name = "T")]
        checkpoint_every: Option<f64>,
        /// Continue the run a snapshot of this case holds (the case's time.end may be later);
        /// frames go to --out, default <output stem>.resumed.mcap.
        #[arg(long, value_name = "SNAPSHOT")]
        resume: Option<PathBuf>,
    },
    /// Run a channel-flow case (`[fluid.les]`) and compare its mean profile and skin friction
    /// with Moser, Kim & Mansour (1999) at Re_tau = 178; writes the profile CSV and an SVG plot.
    Validate {
        /// Case file (TOML), e.g. cases/channel_re180.toml.
        case: PathBuf,
        /// Output MCAP file; overrides the case's output.path.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Compare this profile CSV of an earlier run of the case instead of running it.
        #[arg(long)]
        from_csv: Option<PathBuf>,
    },
    /// Validate a case and print its derived quantities.
    Check {
        /// Case file (TOML).
        case: PathBuf,
    },
    /// Compare saltation summaries (`<stem>.summary.json` of runs with `[statistics]`) with the
    /// flume record: writes DIR/report.md and SVG plots of hop height, length and velocity
    /// against the transport stage and of q* against the Shields number.
    Report {
        /// Summary files.
        #[arg(required = true)]
        summaries: Vec<PathBuf>,
        /// Folder for report.md and the plots.
        #[arg(long)]
        out: PathBuf,
    },
    /// Measure what a knob's settings cost and do to the scene's observables (settling: w_t,
    /// t_63; impact: e, t_c; saltation: Hs, Ls, Up, q*; channel: C_f, U_b+) against a reference;
    /// prints the table, writes CSV and an error-against-cost plot (SVG, PNG) with its Pareto
    /// front.
    Tradeoff {
        /// Case file (TOML).
        case: PathBuf,
        /// A case key path (e.g. forces.basset.window_steps, time.step, contacts.youngs_modulus,
        /// fluid.les.cells) or a derived knob: dem_step_of_rayleigh, softened_youngs_modulus, force_off, dem_substeps.
        #[arg(long)]
        knob: String,
        /// Settings as TOML literals separated by ';' (e.g. "64;16;4", "[32, 12, 32];[16, 6, 16]",
        /// "none;lift;basset"); the first is the reference unless --reference is given.
        #[arg(long)]
        values: String,
        /// The reference setting (a TOML literal); a channel without it is compared with MKM.
        #[arg(long)]
        reference: Option<String>,
        /// Folder for the CSV and the plots (default tradeoff_<case>_<knob>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Runs per setting; the cost reported is the fastest.
        #[arg(long, default_value_t = 1)]
        repeat: u32,
    },
    /// Write a run's MCAP file as ParaView time series (.pvd of .vtp grains and .vtr flow
    /// slices and fields on the grid's own coordinates), from the file alone.
    Export {
        /// MCAP file written by `saltus run`.
        file: PathBuf,
        /// Folder for the .pvd collections and their files.
        #[arg(long)]
        vtk: PathBuf,
    },
    /// Run a case (typically a pour) to its end and save the grains as a bed file (CSV) that
    /// other cases load with [particles.bed_file].
    Bed {
        /// Case file (TOML).
        case: PathBuf,
        /// Bed file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the case-file reference: every key with its unit, default and allowed values.
    Schema {
        /// As the Markdown table of docs/guide/case-files.md (which is generated this way).
        #[arg(long)]
        markdown: bool,
    },
}

fn load(path: Option<&Path>) -> Result<(Case, String), CaseError> {
    match path {
        None => Ok((Case::from_toml_str(DEFAULT_CASE, DEFAULT_CASE_ORIGIN)?, DEFAULT_CASE.to_string())),
        Some(p) => Case::load_with_text(p),
    }
}

/// How a run starts and what it keeps besides its frames.
#[derive(Default)]
struct Continuity {
    checkpoint_every: Option<f64>,
    resume: Option<PathBuf>,
}

fn run(case_path: Option<&Path>, out: Option<&Path>, end: Option<f64>, continuity: Continuity) -> ExitCode {
    run_then(case_path, out, end, continuity, |_, _, _| ExitCode::SUCCESS)
}

/// `path` with its extension replaced by `ext`.
fn beside(path: &Path, ext: &str) -> PathBuf {
    path.with_extension(ext)
}

/// Runs a case and, when it succeeds, hands the finished simulation to `after`.
fn run_then(
    case_path: Option<&Path>,
    out: Option<&Path>,
    end: Option<f64>,
    continuity: Continuity,
    after: impl FnOnce(&Case, &Simulation, f64) -> ExitCode,
) -> ExitCode {
    if let Some(t) = continuity.checkpoint_every.filter(|t| !(t.is_finite() && *t > 0.0)) {
        eprintln!("error: --checkpoint-every: {t} s; allowed: a positive, finite number of simulated seconds");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let (mut case, text) = match load(case_path) {
        Ok(c) => c,
        Err(e) => return refuse(&e),
    };
    if let Some(end) = end {
        case.time.end = end;
        if let Err(e) = case.validate() {
            return refuse(&e);
        }
    }
    let default_out = PathBuf::from(case.output_path());
    let out = out.map(Path::to_path_buf).unwrap_or_else(|| match continuity.resume {
        Some(_) => beside(&default_out, "resumed.mcap"),
        None => default_out.clone(),
    });
    let built = match &continuity.resume {
        Some(snapshot) => Simulation::resume(&case, snapshot, Some((&out, &text))),
        None => Simulation::new(&case, Some((&out, &text))),
    };
    let built = built.and_then(|mut sim| match continuity.checkpoint_every {
        Some(every) => sim.checkpoint_every(every, beside(&out, "snapshot"), &case).map(|_| sim),
        None => Ok(sim),
    });
    let mut sim = match built {
        Ok(s) => s,
        Err(e @ RunError::Input(_)) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    stop_on_signals();
    sim.stop_when(&STOP);
    let from = match &continuity.resume {
        Some(p) => format!(" from {} at t = {:.6e} s (step {})", p.display(), sim.clock().time, sim.clock().step),
        None => String::new(),
    };
    eprintln!(
        "saltus: running {}{from} ({} steps of {:e} s) -> {}",
        case.name,
        sim.total_steps(),
        case.dem_step(),
        out.display()
    );
    let bar = ProgressBar::new(sim.total_steps());
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {msg}  {per_sec}  ETA {eta}")
            .expect("valid progress template"),
    );
    let started = Instant::now();
    // Without a terminal (logs, batch jobs) the bar is hidden: print a line every tenth instead.
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut next_tenth = 1;
    let result = sim.run(|p| {
        bar.set_position(p.step);
        bar.set_message(format!("t = {:.4} s", p.time));
        if !terminal && p.step * 10 >= next_tenth * p.steps.max(1) {
            eprintln!(
                "saltus: {}0 % ({}/{} steps, t = {:.4} s, {:.0} s elapsed)",
                next_tenth,
                p.step,
                p.steps,
                p.time,
                started.elapsed().as_secs_f64()
            );
            next_tenth += 1;
        }
    });
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    match result {
        Ok(summary) => {
            println!("case        {}", case.name);
            println!("steps       {} (t = {:.6} s)", summary.steps, summary.time);
            println!("particles   {}", summary.particles.len());
            println!("frames      {} -> {}", summary.frames, out.display());
            println!(
                "wall time   {wall:.3} s ({:.3e} particle-steps/s)",
                (summary.steps as f64 * summary.particles.len() as f64) / wall
            );
            if let Some(p) = summary.particles.first() {
                println!(
                    "particle 0  position [{:.6e}, {:.6e}, {:.6e}] m, velocity [{:.6e}, {:.6e}, {:.6e}] m/s",
                    p.position.x, p.position.y, p.position.z, p.velocity.x, p.velocity.y, p.velocity.z
                );
            }
            if let Some(les) = sim.world().get_resource::<saltus::systems::les_flow::LesFlow>() {
                println!("fluid       {} LES steps on {:?} cells", les.steps, les.flow.grid.n);
                for path in les.profiles.iter().chain(les.save.iter()) {
                    println!("wrote       {path}");
                }
            }
            for path in &summary.written {
                println!("wrote       {}", path.display());
            }
            if let Some(stats) = sim.world().get_resource::<saltus::systems::statistics::Saltation>() {
                println!("hops        {}", stats.summary(wall).headline());
                if let Some(n) = &stats.near_bed {
                    println!(
                        "near bed    mean u against the rough-wall log law (ks = 2.5 D) at {} levels: rms {:.1} %, largest {:+.1} %; fitted u*/u* {:.2}, ks/D {:.2}",
                        n.levels,
                        100.0 * n.rms_deviation,
                        100.0 * n.max_deviation,
                        n.fitted_friction_velocity / n.friction_velocity,
                        n.fitted_roughness / stats.scene.diameter
                    );
                }
            }
            after(&case, &sim, wall)
        }
        Err(e @ RunError::Stopped { fault: FaultKind::Interrupted { .. }, .. }) => {
            eprintln!("saltus: {e}");
            ExitCode::from(128 + SIGNAL.load(Ordering::Relaxed).clamp(1, 127) as u8)
        }
        Err(e @ RunError::Stopped { fault: FaultKind::Unstable { .. } | FaultKind::FluidUnstable { .. }, .. }) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_UNSTABLE)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn export(file: &Path, dir: &Path) -> ExitCode {
    match saltus::export::export_vtk(file, dir) {
        Ok(done) => {
            for (series, (pvd, n)) in &done.series {
                println!("{series:<16} {n} frames -> {}", pvd.display());
            }
            ExitCode::SUCCESS
        }
        Err(e @ saltus::export::ExportError::Input(_)) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Prints the MKM comparison table for a wall-unit profile and its skin friction.
fn print_comparison(profile: &[(f64, f64)], cf: f64) {
    println!(
        "skin friction C_f = {cf:.4e} vs MKM {:.3e}: {:+.2} %",
        saltus::validation::MKM_SKIN_FRICTION,
        100.0 * (cf / saltus::validation::MKM_SKIN_FRICTION - 1.0)
    );
    println!("{:>8} {:>9} {:>9} {:>9}", "y+", "MKM U+", "U+", "error");
    for r in saltus::validation::compare(profile) {
        match (r.ours, r.relative_error()) {
            (Some(u), Some(e)) => println!("{:>8.0} {:>9.3} {:>9.3} {:>+8.2}%", r.y_plus, r.reference, u, 100.0 * e),
            _ => println!("{:>8.0} {:>9.3} {:>9} {:>9}", r.y_plus, r.reference, "-", "-"),
        }
    }
}

fn compare_csv(case_path: &Path, csv: &Path) -> ExitCode {
    let case = match load(Some(case_path)) {
        Ok((case, _)) => case,
        Err(e) => return refuse(&e),
    };
    let Some(spec) = case.fluid.les.as_ref() else {
        eprintln!("error: fluid.les: missing: `saltus validate` takes a channel-flow case ([fluid.les])");
        return ExitCode::from(EXIT_BAD_INPUT);
    };
    let text = match std::fs::read_to_string(csv) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: --from-csv {}: {e}", csv.display());
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    match saltus::validation::read_profile_csv(&text, spec.top == saltus::case::TopKind::NoSlip) {
        Ok((profile, cf)) => {
            println!("{}: profile from {}", case.name, csv.display());
            print_comparison(&profile, cf);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: --from-csv {}: not a saltus profile CSV ({e})", csv.display());
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

fn validate(case_path: &Path, out: Option<&Path>) -> ExitCode {
    match load(Some(case_path)) {
        Ok((case, _)) if case.fluid.les.is_none() => {
            eprintln!("error: fluid.les: missing: `saltus validate` takes a channel-flow case ([fluid.les])");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        Err(e) => return refuse(&e),
        Ok(_) => {}
    }
    run_then(Some(case_path), out, None, Continuity::default(), |case, sim, wall| {
        let les = sim.world().resource::<saltus::systems::les_flow::LesFlow>();
        let spec = case.fluid.les.as_ref().expect("checked above");
        let closed = spec.top == saltus::case::TopKind::NoSlip;
        let Some(means) = les.statistics.means(&les.flow) else {
            eprintln!("error: no statistics: time.end is before fluid.les.statistics_from");
            return ExitCode::FAILURE;
        };
        let nu = les.flow.nu;
        let ut = means.friction_velocity();
        let profile = means.wall_units(nu, closed);
        let re_tau = ut * spec.shear_height() / nu;
        let kind = if closed { "closed" } else { "open" };
        println!();
        println!(
            "{kind} channel, {:?} cells, {:?} closure: Re_tau = {re_tau:.1} (u_tau {ut:.5e} m/s), {} samples over t = {:.3} .. {:.3} s ({:.1} h/u_tau)",
            spec.cells,
            spec.closure,
            les.statistics.samples,
            les.statistics.span.0,
            les.statistics.span.1,
            (les.statistics.span.1 - les.statistics.span.0) * ut / spec.shear_height()
        );
        let cf = means.skin_friction();
        println!("U_b = {:.5e} m/s, U_b+ = {:.3}", means.bulk, means.bulk / ut);
        print_comparison(&profile, cf);
        let stem = les.profiles.clone().unwrap_or_else(|| format!("{}_profiles.csv", case.name));
        let svg = std::path::Path::new(&stem).with_extension("svg");
        let title = format!("{} ({kind} channel, Re_tau {re_tau:.0}, C_f {cf:.3e})", case.name);
        if let Err(e) = std::fs::write(&svg, saltus::validation::plot_svg(&title, &profile)) {
            eprintln!("error: cannot write {}: {e}", svg.display());
            return ExitCode::FAILURE;
        }
        if les.profiles.is_none() {
            if let Err(e) = std::fs::write(&stem, means.csv(nu, les.statistics.span, les.statistics.samples)) {
                eprintln!("error: cannot write {stem}: {e}");
                return ExitCode::FAILURE;
            }
        }
        println!("profile CSV {stem}, plot {}", svg.display());
        println!("run time    {wall:.1} s wall");
        ExitCode::SUCCESS
    })
}

fn bed(case_path: &Path, out: &Path) -> ExitCode {
    let (case, _) = match load(Some(case_path)) {
        Ok(c) => c,
        Err(e) => return refuse(&e),
    };
    let mut sim = match Simulation::new(&case, None) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let bar = ProgressBar::new(sim.total_steps());
    let result = sim.run(|p| bar.set_position(p.step));
    bar.finish_and_clear();
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_UNSTABLE);
        }
    };
    let mut grains = case.grains();
    for p in &summary.particles {
        grains[p.id as usize].position = [p.position.x, p.position.y, p.position.z];
    }
    let speed = summary.particles.iter().map(|p| p.velocity.norm()).fold(0.0, f64::max);
    if let Err(e) = std::fs::write(out, saltus::bed::write_bed_csv(&grains)) {
        eprintln!("error: cannot write {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    println!(
        "bed         {} grains -> {} (t = {:.4} s, fastest grain {speed:.3e} m/s)",
        grains.len(),
        out.display(),
        summary.time
    );
    ExitCode::SUCCESS
}

fn report(summaries: &[PathBuf], out: &Path) -> ExitCode {
    let mut runs = Vec::new();
    for p in summaries {
        let parsed = std::fs::read_to_string(p)
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str::<saltus::saltation::summary::Summary>(&t).map_err(|e| e.to_string()));
        match parsed {
            Ok(s) => runs.push(s),
            Err(e) => {
                eprintln!(
                    "error: {}: not a saltus summary ({e}); give the <stem>.summary.json of a run with [statistics]",
                    p.display()
                );
                return ExitCode::from(EXIT_BAD_INPUT);
            }
        }
    }
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("error: --out {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    let mut files = vec![(String::from("report.md"), saltus::saltation::report::markdown(&runs).into_bytes())];
    for (stem, svg, png) in saltus::saltation::report::plots(&runs) {
        files.push((format!("{stem}.svg"), svg.into_bytes()));
        files.push((format!("{stem}.png"), png));
    }
    for (name, bytes) in files {
        let path = out.join(name);
        if let Err(e) = std::fs::write(&path, bytes) {
            eprintln!("error: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("wrote       {}", path.display());
    }
    ExitCode::SUCCESS
}

fn refuse(e: &CaseError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(EXIT_BAD_INPUT)
}

/// The case-file reference, as Markdown or as one key per line.
fn schema(markdown: bool) -> String {
    use saltus::case::keys;
    if markdown {
        return keys::reference_markdown();
    }
    let plain = |s: &str| s.replace('`', "");
    keys::rows()
        .map(|k| {
            let fields = [("unit", k.unit), ("default", k.default), ("allowed", k.allowed)];
            let facts: Vec<String> =
                fields.iter().filter(|f| !f.1.is_empty()).map(|(n, v)| format!("{n}: {}", plain(v))).collect();
            format!("{}\n    {}\n    {}\n", plain(k.name), facts.join("; "), plain(k.meaning))
        })
        .collect()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Command::Run { case, out, end, checkpoint_every, resume } => run(
            case.as_deref(),
            out.as_deref(),
            *end,
            Continuity { checkpoint_every: *checkpoint_every, resume: resume.clone() },
        ),
        Command::Validate { case, out, from_csv: None } => validate(case, out.as_deref()),
        Command::Validate { case, from_csv: Some(csv), .. } => compare_csv(case, csv),
        Command::Bed { case, out } => bed(case, out),
        Command::Export { file, vtk } => export(file, vtk),
        Command::Report { summaries, out } => report(summaries, out),
        Command::Tradeoff { case, knob, values, reference, out, repeat } => tradeoff::command(
            &tradeoff::Request {
                case,
                knob,
                values,
                reference: reference.as_deref(),
                out: out.as_deref(),
                repeat: *repeat,
            },
            EXIT_BAD_INPUT,
        ),
        Command::Schema { markdown } => {
            print!("{}", schema(*markdown));
            ExitCode::SUCCESS
        }
        Command::Check { case } => match load(Some(case)) {
            Ok((case, _)) => {
                print!("{}", check::report(&case));
                ExitCode::SUCCESS
            }
            Err(e) => refuse(&e),
        },
    }
}
