//! The `saltus` command line.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use saltus::case::{Case, CaseError, DEFAULT_CASE, DEFAULT_CASE_ORIGIN};
use saltus::systems::run::{RunError, Simulation};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod check;

/// Exit code for a refused case or command line.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a run that went unstable.
const EXIT_UNSTABLE: u8 = 3;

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
        /// Case file (TOML). Without it, the embedded default case (cases/settling_grain.toml).
        case: Option<PathBuf>,
        /// Output MCAP file; overrides the case's output.path.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a case and print its derived quantities.
    Check {
        /// Case file (TOML).
        case: PathBuf,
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
}

fn load(path: Option<&Path>) -> Result<(Case, String), CaseError> {
    match path {
        None => Ok((Case::from_toml_str(DEFAULT_CASE, DEFAULT_CASE_ORIGIN)?, DEFAULT_CASE.to_string())),
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| CaseError::Io { path: p.display().to_string(), message: e.to_string() })?;
            Ok((Case::from_toml_str(&text, &p.display().to_string())?, text))
        }
    }
}

fn run(case_path: Option<&Path>, out: Option<&Path>) -> ExitCode {
    let (case, text) = match load(case_path) {
        Ok(c) => c,
        Err(e) => return refuse(&e),
    };
    let out = out.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(case.output_path()));
    let mut sim = match Simulation::new(&case, Some((&out, &text))) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    eprintln!(
        "saltus: running {} ({} steps of {:e} s) -> {}",
        case.name,
        sim.total_steps(),
        case.time.step,
        out.display()
    );
    let bar = ProgressBar::new(sim.total_steps());
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {msg}  {per_sec}  ETA {eta}")
            .expect("valid progress template"),
    );
    let started = Instant::now();
    let result = sim.run(|p| {
        bar.set_position(p.step);
        bar.set_message(format!("t = {:.4} s", p.time));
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
            ExitCode::SUCCESS
        }
        Err(e @ (RunError::Unstable { .. } | RunError::FluidUnstable { .. })) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_UNSTABLE)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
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

fn refuse(e: &CaseError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(EXIT_BAD_INPUT)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Command::Run { case, out } => run(case.as_deref(), out.as_deref()),
        Command::Bed { case, out } => bed(case, out),
        Command::Check { case } => match load(Some(case)) {
            Ok((case, _)) => {
                print!("{}", check::report(&case));
                ExitCode::SUCCESS
            }
            Err(e) => refuse(&e),
        },
    }
}
