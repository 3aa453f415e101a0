//! `saltus run`: a case to its end (or from a snapshot), with a progress bar, a summary, and
//! an orderly stop on SIGINT / SIGTERM.

use super::{EXIT_BAD_INPUT, EXIT_UNSTABLE, beside, load};
use indicatif::{ProgressBar, ProgressStyle};
use saltus::case::Case;
use saltus::systems::resources::FaultKind;
use saltus::systems::run::{RunError, Simulation};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Instant;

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

/// How a run starts and what it keeps besides its frames.
#[derive(Default)]
pub(super) struct Continuity {
    pub(super) checkpoint_every: Option<f64>,
    pub(super) resume: Option<PathBuf>,
}

pub(super) fn run(case_path: Option<&Path>, out: Option<&Path>, end: Option<f64>, continuity: Continuity) -> ExitCode {
    run_then(case_path, out, end, continuity, |_, _, _| ExitCode::SUCCESS)
}

/// What a run starts from: the case (with `--end` applied and checked), its text, and the
/// output file; or the refusal of a bad argument or case.
pub(super) fn prepare(
    case_path: Option<&Path>,
    out: Option<&Path>,
    end: Option<f64>,
    continuity: &Continuity,
) -> Result<(Case, String, PathBuf), String> {
    if let Some(t) = continuity.checkpoint_every.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(format!("--checkpoint-every: {t} s; allowed: a positive, finite number of simulated seconds"));
    }
    let (mut case, text) = load(case_path).map_err(|e| e.to_string())?;
    if let Some(end) = end {
        case.time.end = end;
        case.validate().map_err(|e| e.to_string())?;
    }
    let default_out = PathBuf::from(case.output_path());
    let out = out.map(Path::to_path_buf).unwrap_or_else(|| match continuity.resume {
        Some(_) => beside(&default_out, "resumed.mcap"),
        None => default_out,
    });
    Ok((case, text, out))
}

/// Runs a case and, when it succeeds, hands the finished simulation to `after`.
pub(super) fn run_then(
    case_path: Option<&Path>,
    out: Option<&Path>,
    end: Option<f64>,
    continuity: Continuity,
    after: impl FnOnce(&Case, &Simulation, f64) -> ExitCode,
) -> ExitCode {
    let (case, text, out) = match prepare(case_path, out, end, &continuity) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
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
            report_flow_and_statistics(&sim, summary.written.iter().map(|p| p.as_path()), wall);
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

/// The end of a run's report after its frames: the LES steps, the files written (the flow's and
/// `written`), the hops' headline and the near-bed check (one process, or rank 0 over ranks).
pub(super) fn report_flow_and_statistics<'a>(sim: &Simulation, written: impl Iterator<Item = &'a Path>, wall: f64) {
    if let Some(les) = sim.world().get_resource::<saltus::systems::les_flow::LesFlow>() {
        println!("fluid       {} LES steps on {:?} cells", les.steps, les.flow.grid.n);
        for path in les.profiles.iter().chain(les.save.iter()) {
            println!("wrote       {path}");
        }
    }
    for path in written {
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
}
