//! The command line: the default run, `check`, and refusal of bad cases with exit code 2.

mod common;
use common::*;

/// The committed case `cases/<name>.toml` with the dotted keys of `set` given their values, as
/// a user would edit its file.
fn edited(name: &str, set: &[(&str, toml::Value)]) -> String {
    common::scene::Scene::committed(name, set).text().to_string()
}

fn settling_text() -> String {
    std::fs::read_to_string(repo_path("cases/settling_grain.toml")).unwrap()
}

/// Writes `text` as a case, runs `saltus check` and `saltus run` on it, and asserts both refuse
/// it with exit code 2 and a message naming `key`.
fn assert_refused(name: &str, text: &str, key: &str) {
    let dir = scratch_dir(&format!("bad_{name}"));
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    for cmd in ["check", "run"] {
        let (code, stdout, stderr) = saltus(&[cmd, path.to_str().unwrap()], &dir);
        assert_eq!(code, 2, "{name}: `saltus {cmd}` exit code; stdout {stdout}; stderr {stderr}");
        assert!(stderr.contains(key), "{name}: `saltus {cmd}` message must name `{key}`:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    }
    assert!(!dir.join("settling_grain.mcap").exists(), "{name}: a refused case writes no output");
}

#[test]
fn unknown_key_is_refused_naming_it() {
    assert_refused("unknown_key", &settling_text().replace("diameter = 5.0e-4", "diamter = 5.0e-4"), "diamter");
}

#[test]
fn misspelt_keys_and_choices_are_refused_suggesting_the_nearest_valid_one() {
    let text = settling_text();
    assert_refused("misspelt_key", &text.replace("diameter = 5.0e-4", "diamter = 5.0e-4"), "did you mean `diameter`?");
    let law = text.replace("law = \"schiller_naumann\"", "law = \"schiler_naumann\"");
    assert_refused("misspelt_choice", &law, "did you mean `schiller_naumann`?");
    let force = text.replace("[forces.added_mass]", "[forces.aded_mass]");
    assert_refused("misspelt_force", &force, "did you mean `added_mass`?");
}

#[test]
fn unknown_force_is_refused_naming_it() {
    assert_refused("unknown_force", &settling_text().replace("[forces.added_mass]", "[forces.added_mas]"), "added_mas");
}

#[test]
fn negative_diameter_is_refused_with_allowed_range() {
    let text = settling_text().replace("diameter = 5.0e-4", "diameter = -5.0e-4");
    assert_refused("negative_diameter", &text, "particles.grains[0].diameter");
    let dir = scratch_dir("bad_negative_diameter_msg");
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let (_, _, stderr) = saltus(&["check", path.to_str().unwrap()], &dir);
    assert!(stderr.contains("-0.0005") && stderr.contains("> 0"), "value and range named: {stderr}");
}

#[test]
fn missing_section_is_refused_naming_it() {
    let text = settling_text();
    let without_time: String = text
        .lines()
        .filter(|l| {
            !(l.starts_with("[time]")
                || l.starts_with("step =")
                || l.starts_with("end =")
                || l.starts_with("output_interval ="))
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_refused("missing_section", &without_time, "time");
}

#[test]
fn wrong_type_is_refused_naming_the_key() {
    assert_refused("wrong_type", &settling_text().replace("density = 2650.0", "density = \"quartz\""), "density");
}

#[test]
fn zero_and_negative_time_step_are_refused() {
    assert_refused("dt_zero", &settling_text().replace("step = 1.0e-4", "step = 0.0"), "time.step");
    assert_refused("dt_negative", &settling_text().replace("step = 1.0e-4", "step = -1.0e-4"), "time.step");
}

#[test]
fn unstable_crank_nicolson_alpha_is_refused_naming_the_stable_limit() {
    let dir = scratch_dir("bad_alpha_msg");
    let path = dir.join("case.toml");
    std::fs::write(&path, settling_text().replace("crank_nicolson_alpha = 0.5", "crank_nicolson_alpha = 0.3")).unwrap();
    let (code, _, stderr) = saltus(&["check", path.to_str().unwrap()], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("integrator.crank_nicolson_alpha") && stderr.contains("0.5 <= value <= 1"), "{stderr}");
}

#[test]
fn a_run_started_as_one_of_several_mpi_ranks_is_refused_with_exit_code_2() {
    let dir = scratch_dir("several_ranks");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_saltus"))
        .args(["check", &repo_path("cases/settling_grain.toml").display().to_string()])
        .env("OMPI_COMM_WORLD_SIZE", "2")
        .current_dir(&dir)
        .output()
        .expect("saltus runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("OMPI_COMM_WORLD_SIZE = 2") && stderr.contains("--ranks 2"), "{stderr}");
    // One rank is an ordinary run.
    let (code, _, stderr) = saltus(&["check", &repo_path("cases/settling_grain.toml").display().to_string()], &dir);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn missing_case_file_is_refused_with_exit_code_2() {
    let dir = scratch_dir("missing_file");
    let (code, _, stderr) = saltus(&["check", "no_such_case.toml"], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("no_such_case.toml"), "{stderr}");
}

#[test]
fn the_embedded_default_case_is_the_saltation_demo_and_runs_to_its_files() {
    // The embedded case is the repository's file, byte for byte.
    let demo = std::fs::read_to_string(repo_path("cases/saltation_demo.toml")).unwrap();
    assert_eq!(saltus::case::DEFAULT_CASE, demo);
    // Its full minute is too long for the suite: the same case with statistics from 1 ms and an
    // end at 4 ms (8 fluid steps, 4000 DEM steps) runs every system the demo runs.
    let dir = scratch_dir("default_run");
    let short = demo.replace("start = 0.15 ", "start = 0.001").replace("end = 0.5 ", "end = 0.004");
    assert_ne!(short, demo, "the demo's start and end lines");
    std::fs::write(dir.join("demo.toml"), short).unwrap();
    let (code, stdout, stderr) = saltus(&["run", "demo.toml"], &dir);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let meta = std::fs::metadata(dir.join("saltation_demo.mcap")).expect("the demo writes saltation_demo.mcap");
    assert!(meta.len() > 1000, "file has content");
    for f in ["saltation_demo.hops.csv", "saltation_demo.summary.json"] {
        assert!(dir.join(f).exists(), "{f} written beside the MCAP: {stdout}");
    }
    assert!(stdout.contains("hops        "), "{stdout}");
}

#[test]
fn run_without_a_case_refuses_an_end_before_the_demos_statistics_start() {
    // `--end` overrides time.end and is validated with the rest of the case.
    let dir = scratch_dir("default_run_short_end");
    let (code, stdout, stderr) = saltus(&["run", "--end", "0.002"], &dir);
    assert_eq!(code, 2, "{stdout}\n{stderr}");
    assert!(stderr.contains("statistics.start") && stderr.contains("time.end = 0.002"), "{stderr}");
    assert!(!dir.join("saltation_demo.mcap").exists(), "a refused run writes no output");
    let (code, _, stderr) = saltus(&["run", "--end=-1"], &dir);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("time.end"), "{stderr}");
}

#[test]
fn check_prints_derived_quantities_of_the_settling_grain() {
    let dir = scratch_dir("check_settling");
    let (code, stdout, _) = saltus(&["check", repo_path("cases/settling_grain.toml").to_str().unwrap()], &dir);
    assert_eq!(code, 0);
    // tau_p = 36.75 ms, w_t = 0.0785 m/s, Re_t = 39.1 (anchors section 2).
    let value_after = |label: &str| -> f64 {
        let rest = &stdout[stdout.find(label).unwrap_or_else(|| panic!("no {label} in {stdout}")) + label.len()..];
        rest.trim_start().split(|c: char| c.is_whitespace() || c == ',').next().unwrap().parse().unwrap()
    };
    assert!((value_after("tau_p") / 36.75e-3 - 1.0).abs() < 1e-3);
    assert!((value_after("w_t =") / 0.0785 - 1.0).abs() < 1e-3);
    assert!((value_after("Re_t =") / 39.1 - 1.0).abs() < 2e-3);
    assert!(stdout.contains("drag, buoyancy_gravity, added_mass"), "{stdout}");
    // One moving grain with the components its three forces need, nothing on the heap.
    assert!(stdout.contains("moving grains   1 grains, 10 components, 300 B per grain\n"), "{stdout}");
    assert!(stdout.contains("AddedMass 16, Drag 16, FluidAtParticle 120,"), "{stdout}");
    assert!(!stdout.contains("Basset"), "{stdout}");
}

#[test]
fn every_case_in_the_cases_folder_passes_check() {
    let dir = scratch_dir("all_cases");
    let mut n = 0;
    for entry in std::fs::read_dir(repo_path("cases")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let (code, _, stderr) = saltus(&["check", path.to_str().unwrap()], &dir);
            assert_eq!(code, 0, "{}: {stderr}", path.display());
            n += 1;
        }
    }
    assert!(n >= 5, "found {n} cases");
}

#[test]
fn check_with_ranks_plans_bricks_that_share_the_bed_and_refuses_bricks_below_the_cut_off() {
    // The LES mobile bed: a 16 x 6 mm box, 2080 grains of 0.5 mm, skin 0.2 D (cut-off 0.6 mm),
    // 32 x 12 x 32 cells. Two ranks cut across x: every grain on one rank, each rank holding
    // half the bed within a row of grains, the LES columns halved.
    let dir = scratch_dir("check_ranks");
    let case = repo_path("cases/saltation_les_mobile_t2.toml");
    let (code, out, err) = saltus(&["check", case.to_str().unwrap(), "--ranks", "2"], &dir);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("ranks           2: 2 x 1 bricks of 8.0000e-3 x 6.0000e-3 m"), "{out}");
    let line = out.lines().find(|l| l.starts_with("grains per rank")).expect("grains per rank");
    let n: Vec<usize> = line.split_whitespace().filter_map(|t| t.parse().ok()).collect();
    assert_eq!(n.len(), 3, "{line}");
    assert_eq!(n[2], 2080);
    assert!(n[0] <= n[1] && n[0] + n[1] >= 2079 && n[1] - n[0] <= 16, "an even share: {line}");
    assert!(out.contains("LES per rank    6144 to 6144 cells ([16, 12, 32] at most)"), "{out}");
    // 29 ranks (a prime) can only be 29 bricks along x, 0.55 mm across: under the cut-off.
    let (code, _, err) = saltus(&["check", case.to_str().unwrap(), "--ranks", "29"], &dir);
    assert_eq!(code, 2);
    assert!(err.contains("--ranks 29") && err.contains("at least 6.0000e-4 m across"), "{err}");
}

#[test]
fn les_courant_number_above_the_rk3_limit_is_refused_naming_it() {
    let text = edited("saltation_les", &[("fluid.les.cfl", 1.5.into())]);
    assert_refused("les_cfl", &text, "fluid.les.cfl");
    let dir = scratch_dir("bad_les_cfl_msg");
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let (_, _, stderr) = saltus(&["check", path.to_str().unwrap()], &dir);
    assert!(stderr.contains("1.5") && stderr.contains("1.7321") && stderr.contains("1.65"), "limits named: {stderr}");
}

#[test]
fn les_kernel_narrower_than_two_cells_is_refused_naming_the_smallest_width() {
    let text = edited("saltation_les", &[("fluid.les.kernel_width", 2.0e-4.into())]);
    assert_refused("les_kernel", &text, "fluid.les.kernel_width");
}

#[test]
fn les_with_both_drivings_or_a_mismatched_periodic_box_is_refused() {
    let both = edited("saltation_les", &[("fluid.les.bulk_velocity", 0.3.into())]);
    assert_refused("les_driving", &both, "fluid.les.friction_velocity");
    let box_mismatch =
        edited("saltation_les", &[("domain.periodic_x", toml::Value::Array(vec![0.0.into(), 2.0e-2.into()]))]);
    assert_refused("les_box", &box_mismatch, "domain.periodic_x");
}

#[test]
fn les_field_of_another_grid_is_refused_on_load() {
    let dir = scratch_dir("bad_les_load_field");
    let field = dir.join("field.bin");
    let grid = saltus::les::Grid::channel([4, 4, 4], [0.01, 0.005, 0.006], 0.0);
    let snap = saltus::les::restart::Snapshot {
        vel: saltus::les::Velocity::zeros(&grid),
        pressure: vec![0.0; grid.cells()],
        grid,
        time: 0.0,
    };
    saltus::les::restart::save(&field, &snap).unwrap();
    let text = edited("saltation_les", &[("fluid.les.load", field.to_str().unwrap().into())]);
    assert_refused("les_load", &text, "fluid.les.load");
}

#[test]
fn contact_threads_beyond_256_are_refused_with_the_allowed_range() {
    let text = edited("bed_pour", &[("contacts.threads", 1000.into())]);
    assert_refused("contact_threads", &text, "contacts.threads");
}

#[test]
fn unknown_contact_detector_is_refused_naming_the_key_and_the_choices() {
    let text = edited("bed_pour", &[("contacts.detection", "octree".into())]);
    assert_refused("contact_detection", &text, "detection");
    let dir = scratch_dir("bad_contact_detection_choices");
    std::fs::write(dir.join("case.toml"), &text).unwrap();
    let (_, _, stderr) = saltus(&["check", dir.join("case.toml").to_str().unwrap()], &dir);
    assert!(stderr.contains("rapier") && stderr.contains("cells"), "the choices are named:\n{stderr}");
}

#[test]
fn contact_skin_outside_its_range_is_refused_with_the_allowed_range() {
    for skin in [0.0, 3.0] {
        let text = edited("bed_pour", &[("contacts.skin", skin.into())]);
        assert_refused("contact_skin", &text, "contacts.skin");
    }
}

#[test]
fn statistics_without_a_periodic_box_or_contacts_is_refused_naming_the_table() {
    let text = std::fs::read_to_string(repo_path("cases/saltation_loglaw_hex_t2.toml")).unwrap();
    let open_box = text.replace("periodic_y = [0.0, 1.0e-2]          # m\n", "");
    assert_refused("statistics_open_box", &open_box, "statistics");
    let bad_lift_off = edited("saltation_loglaw_hex_t2", &[("statistics.lift_off", (-1.0).into())]);
    assert_refused("statistics_lift_off", &bad_lift_off, "statistics.lift_off");
    let late = edited("saltation_loglaw_hex_t2", &[("statistics.start", 5.0.into())]);
    assert_refused("statistics_start", &late, "statistics.start");
}

#[test]
fn stokes_restitution_in_vacuum_is_refused_naming_the_key() {
    let text = edited("bed_pour", &[("contacts.restitution_model", "stokes".into())]);
    assert_refused("stokes_in_vacuum", &text, "contacts.restitution_model");
}

#[test]
fn sigint_stops_a_run_at_a_step_with_its_output_complete() {
    // The embedded demo runs for about a minute: interrupted a second after it started writing,
    // it must exit with 128 + SIGINT and leave a complete file (summary and index) that the
    // independent reader decodes, with the statistics beside it.
    let dir = scratch_dir("sigint");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_saltus"))
        .arg("run")
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("saltus starts");
    let file = dir.join("saltation_demo.mcap");
    let began = std::time::Instant::now();
    while !file.exists() && began.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted after step") && stderr.contains("complete"), "{stderr}");
    let reader = std::process::Command::new("python3")
        .arg(repo_path("tests/read_mcap.py"))
        .arg(&file)
        .output()
        .expect("python3 runs");
    assert!(reader.status.success(), "indexed read: {}", String::from_utf8_lossy(&reader.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&reader.stdout).unwrap();
    assert!(summary["topics"]["/particles"]["count"].as_u64().unwrap() >= 1, "{summary}");
    assert!(summary["stream_error"].is_null(), "{summary}");
    assert!(dir.join("saltation_demo.summary.json").exists(), "statistics written on interrupt");
}

/// Chunk records of MCAP bytes `b` whose length has been written, up to the first open one or
/// the end (a record is an opcode byte, a little-endian u64 length and the body).
fn closed_chunks(b: &[u8]) -> usize {
    const CHUNK: u8 = 0x06;
    let (mut at, mut closed) = (8, 0);
    while let Some(head) = b.get(at..at + 9) {
        let length = u64::from_le_bytes(head[1..9].try_into().unwrap());
        match (at + 9).checked_add(length as usize).filter(|&end| length != u64::MAX && end <= b.len()) {
            Some(end) => {
                closed += (head[0] == CHUNK) as usize;
                at = end;
            }
            None => break,
        }
    }
    closed
}

#[test]
fn sigkill_leaves_every_chunk_written_before_it_readable() {
    // A killed run has no chance to write the summary: the file must stream up to its last
    // complete chunk. Chunks close at least every `FLUSH_AFTER` of wall time, so waiting for the
    // file to grow twice past its header sees two chunks out before the kill.
    let dir = scratch_dir("sigkill");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_saltus"))
        .arg("run")
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("saltus starts");
    let file = dir.join("saltation_demo.mcap");
    let size = || std::fs::metadata(&file).map_or(0, |m| m.len());
    let began = std::time::Instant::now();
    // The file grows while a chunk is open (its length is written when it closes), so wait for
    // two closed chunks rather than for growth.
    let mut closed = 0;
    while closed < 2 && began.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        closed = closed_chunks(&std::fs::read(&file).unwrap_or_default());
    }
    assert!(closed >= 2, "{closed} chunks closed in {:?}", began.elapsed());
    child.kill().expect("SIGKILL");
    child.wait().unwrap();
    let reader = std::process::Command::new("python3")
        .arg(repo_path("tests/read_mcap.py"))
        .args([file.to_str().unwrap(), "--stream"])
        .output()
        .expect("python3 runs");
    assert!(reader.status.success(), "streamed read: {}", String::from_utf8_lossy(&reader.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&reader.stdout).unwrap();
    let state = &summary["topics"]["/particles/state"];
    let frames = state["count"].as_u64().unwrap_or(0);
    println!("killed at {} bytes after {:?}: {frames} frames read back", size(), began.elapsed());
    assert!(frames >= 2, "{summary}");
    let times: Vec<u64> = state["log_times"].as_array().unwrap().iter().map(|t| t.as_u64().unwrap()).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "frames in time order: {times:?}");
    let last = state["last"]["particles"].as_array().unwrap();
    assert!(!last.is_empty());
    for p in last {
        for key in ["position", "velocity", "spin"] {
            assert!(p[key].as_array().unwrap().iter().all(|v| v.as_f64().is_some_and(f64::is_finite)), "{p}");
        }
    }
}
