//! `saltus tradeoff`: a knob's settings measured against a reference, with its refusals.

mod common;
use common::*;

/// The CSV rows of one observable: (setting, value, relative error).
fn rows(csv: &str, observable: &str) -> Vec<(String, f64, f64)> {
    csv.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f.len() >= 10 && f[2] == observable && f[9] == "ok")
                .then(|| (f[1].trim_matches('"').to_string(), f[4].parse().unwrap(), f[6].parse().unwrap()))
        })
        .collect()
}

#[test]
fn tradeoff_of_the_settling_step_measures_errors_that_grow_with_the_step_against_the_finest_run() {
    let dir = scratch_dir("tradeoff_settling");
    let case = repo_path("cases/settling_grain.toml");
    let (code, stdout, stderr) = saltus(
        &["tradeoff", case.to_str().unwrap(), "--knob", "time.step", "--values", "1e-5;1e-3;2e-3;4e-3", "--out", "out"],
        &dir,
    );
    assert_eq!(code, 0, "{stderr}");
    println!("{stdout}");
    let csv = std::fs::read_to_string(dir.join("out/settling_grain_time_step.csv")).unwrap();
    for ext in ["svg", "png"] {
        assert!(dir.join(format!("out/settling_grain_time_step.{ext}")).exists());
    }
    let t63 = rows(&csv, "t_63");
    assert_eq!(t63.len(), 4);
    // The reference against the anchor: 12.9 ms with added mass (anchors section 2).
    assert!((t63[0].1 / 12.9e-3 - 1.0).abs() < 0.01, "{}", t63[0].1);
    assert_eq!(t63[0].2, 0.0, "the reference against itself");
    // The error grows with the step (Crank–Nicolson and the crossing interpolated between steps
    // are both second order and of opposite signs, so the measured order wanders from 0.6 to
    // 3), and 4 ms (0.09 tau_A) still holds t_63 within 1 %.
    for w in t63[1..].windows(2) {
        assert!(w[1].2 > w[0].2, "error from {} to {}: {:e} -> {:e}", w[0].0, w[1].0, w[0].2, w[1].2);
    }
    assert!(t63[3].2 < 0.01, "{t63:?}");
    let w_t = rows(&csv, "w_t");
    assert!(w_t.iter().all(|r| r.2 < 1e-9), "the terminal velocity does not depend on the step: {w_t:?}");
    assert!(stdout.contains("Cheapest setting within 1 % / 5 % / 10 %"), "{stdout}");
}

#[test]
fn tradeoff_reports_a_step_beyond_the_rayleigh_limit_as_refused_with_the_limit() {
    let dir = scratch_dir("tradeoff_impact");
    let case = repo_path("cases/wall_impact.toml");
    let (code, stdout, stderr) = saltus(
        &[
            "tradeoff",
            case.to_str().unwrap(),
            "--knob",
            "dem_step_of_rayleigh",
            "--values",
            "0.02;0.2;0.3",
            "--out",
            ".",
        ],
        &dir,
    );
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("wall_impact_dem_step_of_rayleigh.csv")).unwrap();
    let e = rows(&csv, "e");
    assert_eq!(e.len(), 2, "{csv}");
    // A dry Hertz impact rebounds at the restitution the damping was built for (0.9), to the
    // resolution of the step.
    assert!((e[0].1 - 0.9).abs() < 0.005, "{e:?}");
    assert!(e[1].2 < 0.01, "0.2 T_R keeps e within 1 %: {e:?}");
    assert!(
        stdout.contains("| 0.3 | refused or failed:") && stdout.contains("max_step_fraction_of_rayleigh (0.2)"),
        "{stdout}"
    );
}

#[test]
fn tradeoff_refuses_an_unknown_knob_a_scene_without_observables_and_a_bad_reference() {
    let dir = scratch_dir("tradeoff_refusals");
    let settling = repo_path("cases/settling_grain.toml");
    let s = settling.to_str().unwrap();
    let (code, _, stderr) = saltus(&["tradeoff", s, "--knob", "stepsize", "--values", "1"], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("--knob stepsize") && stderr.contains("dem_step_of_rayleigh"), "{stderr}");
    let (code, _, stderr) = saltus(&["tradeoff", s, "--knob", "time.step", "--values", ";"], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("--values"), "{stderr}");
    let (code, _, stderr) = saltus(&["tradeoff", s, "--knob", "time.step", "--values", "1e-4", "--reference=-1"], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("time.step") && stderr.contains("allowed"), "{stderr}");
    let pour = repo_path("cases/bed_pour.toml");
    let (code, _, stderr) =
        saltus(&["tradeoff", pour.to_str().unwrap(), "--knob", "time.step", "--values", "1e-5"], &dir);
    assert_eq!(code, 2);
    assert!(stderr.contains("no observables"), "{stderr}");
}
