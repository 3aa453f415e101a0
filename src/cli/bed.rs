//! `saltus bed`: a case run to its end, every grain saved as a bed file.

use super::{EXIT_UNSTABLE, load, refuse};
use indicatif::ProgressBar;
use saltus::systems::run::Simulation;
use std::path::Path;
use std::process::ExitCode;

pub(super) fn bed(case_path: &Path, out: &Path) -> ExitCode {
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
