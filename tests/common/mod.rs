//! Helpers shared by the system-level tests.
#![allow(dead_code)]

use saltus::case::Case;
use saltus::systems::run::Simulation;
use std::path::{Path, PathBuf};

/// The repository's settling-grain case.
pub fn settling_case() -> Case {
    Case::load(&repo_path("cases/settling_grain.toml")).expect("cases/settling_grain.toml is valid")
}

pub fn repo_path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A fresh scratch folder for one test.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Vertical velocity of particle 0 after each step, starting with the initial value: (t [s], u_z [m/s]).
pub fn vertical_velocity_history(case: &Case) -> Vec<(f64, f64)> {
    let mut sim = Simulation::new(case, None).expect("simulation builds");
    let mut out = vec![(0.0, sim.particles()[0].velocity.z)];
    for _ in 0..sim.total_steps() {
        assert!(sim.step_once().is_none(), "step faulted");
        out.push((sim.clock().time, sim.particles()[0].velocity.z));
    }
    out
}

/// First time [s] at which |u| reaches `level`, linearly interpolated between steps.
pub fn time_to_reach(history: &[(f64, f64)], level: f64) -> f64 {
    for w in history.windows(2) {
        let (a, b) = (w[0].1.abs(), w[1].1.abs());
        if a < level && b >= level {
            return w[0].0 + (level - a) / (b - a) * (w[1].0 - w[0].0);
        }
    }
    panic!("level {level} never reached");
}

/// Runs the `saltus` binary with `args` in `cwd`; returns (exit code, stdout, stderr).
pub fn saltus(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_saltus"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("saltus binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
