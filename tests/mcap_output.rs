//! The MCAP file decoded by an independent reader: the PyPI packages `mcap` and
//! `mcap-protobuf-support` (installed by `.ci/run`), using only what the file holds.

mod common;
use common::*;
use saltus::systems::run::Simulation;
use std::path::Path;
use std::process::Command;

fn python_summary(file: &Path, extra: &[&str]) -> serde_json::Value {
    let out = Command::new("python3")
        .arg(repo_path("tests/read_mcap.py"))
        .arg(file)
        .args(extra)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "the Python reader failed (needs `python3 -m pip install mcap mcap-protobuf-support`):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("reader prints JSON")
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("number")
}

#[test]
fn python_reader_decodes_every_channel_with_frames_and_positions_of_the_run() {
    let dir = scratch_dir("mcap_output");
    let file = dir.join("settling.mcap");
    let case_path = repo_path("cases/settling_grain.toml");
    let (code, stdout, stderr) = saltus(&["run", case_path.to_str().unwrap(), "--out", file.to_str().unwrap()], &dir);
    assert_eq!(code, 0, "saltus run failed: {stdout}\n{stderr}");

    // The same case through the library gives the state the file's last frame must hold.
    let case = settling_case();
    let mut sim = Simulation::new(&case, None).unwrap();
    let summary = sim.run(|_| {}).unwrap();
    let expected = summary.particles[0];
    let frames = (case.time.end / case.time.output_interval).round() as u64 + 1;

    let s = python_summary(&file, &[]);
    let topics = &s["topics"];
    for (topic, schema) in [
        ("/particles", "foxglove.SceneUpdate"),
        ("/particles/cloud", "foxglove.PointCloud"),
        ("/particles/state", "particlestates.ParticleStates"),
    ] {
        let t = &topics[topic];
        assert_eq!(t["schema"], schema, "{topic} schema");
        assert_eq!(t["count"].as_u64(), Some(frames), "{topic} frame count");
        // Log time is simulated time in ns: frame k at k * output_interval.
        let times = t["log_times"].as_array().unwrap();
        for (k, lt) in times.iter().enumerate() {
            let want = (k as f64 * case.time.output_interval * 1e9).round() as u64;
            assert_eq!(lt.as_u64(), Some(want), "{topic} frame {k} log time");
        }
    }
    let state = &topics["/particles/state"]["last"];
    assert!((f(&state["time"]) - case.time.end).abs() < 1e-12);
    let p = &state["particles"][0];
    assert_eq!(p["id"].as_u64(), Some(0));
    for k in 0..3 {
        // Protobuf doubles: bit-exact.
        assert_eq!(f(&p["position"][k]), expected.position[k], "state position {k}");
        assert_eq!(f(&p["velocity"][k]), expected.velocity[k], "state velocity {k}");
        assert_eq!(f(&p["spin"][k]), expected.spin[k], "state spin {k}");
    }
    let scene = &topics["/particles"]["last"];
    assert_eq!(scene["frame_id"], "world");
    for k in 0..3 {
        assert_eq!(f(&scene["centres"][0][k]), expected.position[k], "sphere centre {k}");
        assert_eq!(f(&scene["diameters"][0][k]), 5e-4, "sphere size {k} is the true diameter");
    }
    let cloud = &topics["/particles/cloud"]["last"];
    assert_eq!(cloud["fields"], serde_json::json!(["x", "y", "z"]));
    for k in 0..3 {
        // f32 points: within half an f32 ulp of the position.
        let got = f(&cloud["points"][0][k]);
        assert!((got - expected.position[k]).abs() <= expected.position[k].abs() * 6e-8 + 1e-30, "cloud {k}: {got}");
    }
    assert_eq!(s["attachments"], serde_json::json!(["settling_grain.toml"]));
}

#[test]
fn unstable_run_stops_naming_particle_and_step_and_leaves_a_readable_file() {
    let dir = scratch_dir("mcap_unstable");
    // Gravity of 1e306 m/s^2 overflows the velocity to infinity within a few steps.
    let text = std::fs::read_to_string(repo_path("cases/settling_grain.toml"))
        .unwrap()
        .replace("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -1.0e306]")
        .replace("output_interval = 1.0e-3", "output_interval = 1.0e-4");
    let case_file = dir.join("unstable.toml");
    std::fs::write(&case_file, text).unwrap();
    let file = dir.join("unstable.mcap");
    let (code, _, stderr) = saltus(&["run", case_file.to_str().unwrap(), "--out", file.to_str().unwrap()], &dir);
    assert_eq!(code, 3, "exit code for an unstable run; stderr: {stderr}");
    assert!(stderr.contains("particle 0") && stderr.contains("step "), "message names particle and step: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let s = python_summary(&file, &[]);
    let frames = s["topics"]["/particles/state"]["count"].as_u64().unwrap();
    assert!(frames >= 1, "frames before the blow-up are kept");
    // Every recorded frame is still finite: the bad step itself is never written.
    let last = &s["topics"]["/particles/state"]["last"]["particles"][0];
    assert!(last["velocity"].as_array().unwrap().iter().all(|v| v.as_f64().is_some_and(f64::is_finite)));
}

#[test]
fn file_cut_short_still_yields_every_complete_chunk() {
    let dir = scratch_dir("mcap_truncated");
    let file = dir.join("long.mcap");
    // Many grains so that the run spans several 1 MiB chunks.
    let text = std::fs::read_to_string(repo_path("cases/settling_grain.toml")).unwrap().replace(
        "[[particles.grains]]",
        "[particles.generator]\ncount = 2000\nseed = 7\ndiameter = 5.0e-4\ndensity = 2650.0\nregion_min = [0.0, 0.0, 0.0]\nregion_max = [0.1, 0.1, 0.1]\n\n[[particles.grains]]",
    );
    let case_file = dir.join("many.toml");
    std::fs::write(&case_file, text).unwrap();
    let (code, _, stderr) = saltus(&["run", case_file.to_str().unwrap(), "--out", file.to_str().unwrap()], &dir);
    assert_eq!(code, 0, "{stderr}");
    let full = python_summary(&file, &[]);
    let total = full["topics"]["/particles/state"]["count"].as_u64().unwrap();
    // Cut the file at 60 %: as if the run had been killed.
    let bytes = std::fs::read(&file).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let partial = python_summary(&cut, &["--stream"]);
    let kept = partial["topics"]["/particles/state"]["count"].as_u64().unwrap_or(0);
    println!("{total} frames in the whole file, {kept} read back from the first 60 %");
    assert!(kept > total / 3 && kept < total, "kept {kept} of {total}");
}
