//! The `saltus` command line: its subcommands and their arguments, and what they share (loading
//! a case, refusing bad input with exit code 2). Each subcommand's work is in a file of its own.

use clap::{Parser, Subcommand};
use saltus::case::{Case, CaseError, DEFAULT_CASE, DEFAULT_CASE_ORIGIN};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod bed;
mod check;
mod export;
mod report;
mod run;
#[cfg(feature = "mpi")]
mod run_ranks;
mod schema;
mod tradeoff;
mod validate;

/// Exit code for a refused case or command line.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a run that went unstable.
const EXIT_UNSTABLE: u8 = 3;

#[derive(Parser)]
#[command(name = "saltus", version, about = "LES-DEM simulator of sediment transport")]
pub struct Cli {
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
        /// Also print the decomposition a run over this many ranks would use (bricks, grains,
        /// ghosts and LES cells per rank, halo sizes, bytes exchanged per step).
        #[arg(long)]
        ranks: Option<usize>,
    },
    /// Compare saltation summaries (`<stem>.summary.json` of runs with `[statistics]`) with the
    /// flume record: writes DIR/report.md and plots (SVG and PNG) of hop height, length and velocity
    /// against the transport stage, of q* and of the moving grains' velocity against the
    /// Shields number.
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

pub(super) fn load(path: Option<&Path>) -> Result<(Case, String), CaseError> {
    match path {
        None => Ok((Case::from_toml_str(DEFAULT_CASE, DEFAULT_CASE_ORIGIN)?, DEFAULT_CASE.to_string())),
        Some(p) => Case::load_with_text(p),
    }
}

/// `path` with its extension replaced by `ext`.
pub(super) fn beside(path: &Path, ext: &str) -> PathBuf {
    path.with_extension(ext)
}

pub(super) fn refuse(e: &CaseError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(EXIT_BAD_INPUT)
}

/// Runs the subcommand the command line names.
pub fn dispatch(cli: Cli) -> ExitCode {
    if let Some(refusal) = started_as_one_of_several_ranks(|k| std::env::var(k).ok()) {
        #[cfg(feature = "mpi")]
        if let Command::Run { case, out, end, checkpoint_every, resume } = &cli.command {
            return run_ranks::run(case.as_deref(), out.as_deref(), *end, *checkpoint_every, resume.as_deref());
        }
        eprintln!("error: {refusal}");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    match &cli.command {
        Command::Run { case, out, end, checkpoint_every, resume } => run::run(
            case.as_deref(),
            out.as_deref(),
            *end,
            run::Continuity { checkpoint_every: *checkpoint_every, resume: resume.clone() },
        ),
        Command::Validate { case, out, from_csv: None } => validate::validate(case, out.as_deref()),
        Command::Validate { case, from_csv: Some(csv), .. } => validate::compare_csv(case, csv),
        Command::Bed { case, out } => bed::bed(case, out),
        Command::Export { file, vtk } => export::export(file, vtk),
        Command::Report { summaries, out } => report::report(summaries, out),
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
            print!("{}", schema::schema(*markdown));
            ExitCode::SUCCESS
        }
        Command::Check { case, ranks } => match load(Some(case)) {
            Ok((case, _)) => {
                let (report, les_steps) = check::report(&case);
                print!("{report}");
                match ranks.map(|n| check::decomposition(&case, n, les_steps)) {
                    Some(Err(e)) => {
                        eprintln!("error: {e}");
                        ExitCode::from(EXIT_BAD_INPUT)
                    }
                    Some(Ok(plan)) => {
                        print!("{plan}");
                        ExitCode::SUCCESS
                    }
                    None => ExitCode::SUCCESS,
                }
            }
            Err(e) => refuse(&e),
        },
    }
}

/// The launchers' variables that give a process its rank count (OpenMPI, MPICH and Slurm's PMI).
const RANK_COUNT_VARIABLES: [&str; 3] = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"];

/// A refusal where this process was started as one of several MPI ranks: the run would repeat
/// on every rank, each writing the same files, since only the pressure solve is distributed so
/// far. `var` reads the environment.
pub fn started_as_one_of_several_ranks(var: impl Fn(&str) -> Option<String>) -> Option<String> {
    RANK_COUNT_VARIABLES.iter().find_map(|&name| {
        let ranks: usize = var(name)?.trim().parse().ok()?;
        (ranks > 1).then(|| {
            format!(
                "saltus was started as one of {name} = {ranks} MPI ranks: only `saltus run`, built with `--features mpi`, runs over ranks (scenes of grains and contacts in a prescribed flow or the coupled LES; README, \"Over MPI ranks\"); anything else would repeat on every rank into the same files. Run it on one process; `saltus check CASE --ranks {ranks}` plans a decomposition"
            )
        })
    })
}
