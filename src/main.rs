//! The `saltus` command line (`src/cli/`, one file per subcommand).

use clap::Parser;
use std::process::ExitCode;

mod cli;

fn main() -> ExitCode {
    cli::dispatch(cli::Cli::parse())
}
