//! `saltus export`: a run's MCAP file as ParaView time series.

use super::EXIT_BAD_INPUT;
use std::path::Path;
use std::process::ExitCode;

pub(super) fn export(file: &Path, dir: &Path) -> ExitCode {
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
