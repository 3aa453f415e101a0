//! `saltus report`: saltation summaries against the flume record.

use super::EXIT_BAD_INPUT;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub(super) fn report(summaries: &[PathBuf], out: &Path) -> ExitCode {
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
    for (stem, figure) in saltus::saltation::report::plots(&runs) {
        match figure.png() {
            Ok(png) => files.push((format!("{stem}.png"), png)),
            Err(e) => {
                eprintln!("error: {stem}.png: {e}");
                return ExitCode::FAILURE;
            }
        }
        files.push((format!("{stem}.svg"), figure.svg().into_bytes()));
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
