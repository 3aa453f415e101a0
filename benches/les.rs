//! Cost of one LES step: nanoseconds per cell per time step on a turbulent-like field, for the
//! grids given on the command line (default 32 64 128), with the share of each part.
//! `cargo bench --bench les -- 32 64 128 [--steps N] [--threads 1,2] [--closure none|smagorinsky|wale]
//! [--repeat R] [--peers csv|run|none] [--roofline]`
//! Per thread count it prints wall-clock ns per cell per step (the fastest of R = 3 runs) and its
//! ratio to one thread, then the ratio to OpenFOAM's pimpleFoam (channel395, LES, WALE) from the
//! peers' harness (`target/peers/peers.csv`, or measured now with `--peers run`), per cell-step
//! and per unit of simulated time h/u*: OpenFOAM's implicit PISO steps are longer. With
//! `--roofline` it measures this machine's streaming bandwidth (triad, in DRAM and in cache)
//! and sets each figure against the bytes a step must stream per cell.

use saltus::les::closures::WALE_CONSTANT;
use saltus::les::{ChannelFlow, Closure, Driving, Grid, Walls};
use saltus::rng::SplitMix64;
use std::f64::consts::PI;
use std::time::Instant;

#[path = "support/peers.rs"]
#[allow(dead_code)]
mod peers;
#[path = "support/roofline.rs"]
mod roofline;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut sizes = Vec::new();
    let mut steps = 20usize;
    let mut threads = vec![1usize];
    let mut closure = Closure::Wale { constant: WALE_CONSTANT };
    let mut repeat = 3usize;
    let mut peer_mode = "csv".to_string();
    let mut with_roofline = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--steps" => steps = it.next().and_then(|s| s.parse().ok()).expect("--steps N"),
            "--threads" => {
                threads =
                    it.next().map(|s| s.split(',').filter_map(|t| t.parse().ok()).collect()).expect("--threads 1,2")
            }
            "--closure" => {
                closure = match it.next().map(String::as_str) {
                    Some("none") => Closure::None,
                    Some("smagorinsky") => Closure::Smagorinsky { constant: 0.1, a_plus: 25.0 },
                    _ => Closure::Wale { constant: WALE_CONSTANT },
                }
            }
            "--repeat" => repeat = it.next().and_then(|s| s.parse().ok()).filter(|&r| r > 0).expect("--repeat R"),
            "--peers" => peer_mode = it.next().cloned().expect("--peers csv|run|none"),
            "--roofline" => with_roofline = true,
            s => sizes.extend(s.parse::<usize>().ok()),
        }
    }
    if sizes.is_empty() {
        sizes = vec![32, 64, 128];
    }
    if peer_mode == "run" {
        if let Err(e) = peers::run_harness(&["--les".to_string(), "--repeat".to_string(), repeat.to_string()]) {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
    println!(
        "closure {closure:?}, {steps} steps per grid (after 2 warm-up steps), fastest of {repeat} runs; {}",
        peers::cpu_model()
    );
    // (cells per side, threads, ns per cell-step, steps per h/u* at the case's CFL number 0.9)
    let mut results: Vec<(usize, usize, f64, f64)> = Vec::new();
    println!(
        "{:>6} {:>7} {:>12} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "cells", "threads", "ns/cell/step", "speed-up", "poisson", "advect", "stress", "closure", "update", "div+corr"
    );
    for n in sizes {
        let mut single = None;
        for &nt in &threads {
            let grid = Grid::channel([n, n, n], [2.0 * PI, PI, 2.0], 1.5);
            let nu = 1.0 / 180.0;
            let mut flow = ChannelFlow::new(grid.clone(), Walls::CLOSED, closure, Driving::PressureGradient(1.0), nu);
            flow.threads = nt;
            let mut rng = SplitMix64::new(1);
            for c in 0..grid.cells() {
                let z = grid.z_centre(c / grid.plane());
                flow.vel.u[c] = 15.0 * z * (2.0 - z) + rng.uniform(-2.0, 2.0);
                flow.vel.v[c] = rng.uniform(-1.0, 1.0);
            }
            let dt = 0.5 * flow.stable_dt(0.5);
            // Bench units: h = 1, u* = 1, so h/u* = 1 and a step at CFL 0.9 covers stable_dt(0.9).
            let steps_per_tau = 1.0 / flow.stable_dt(0.9);
            for _ in 0..2 {
                flow.step(dt);
            }
            let start = flow.vel.clone();
            let mut per = f64::INFINITY;
            let mut timings = flow.timings;
            for _ in 0..repeat {
                flow.vel = start.clone();
                flow.timings = Default::default();
                let begun = Instant::now();
                for _ in 0..steps {
                    flow.step(dt);
                }
                let wall = begun.elapsed().as_secs_f64();
                let this = wall / (steps * grid.cells()) as f64 * 1e9;
                if this < per {
                    per = this;
                    timings = flow.timings;
                }
            }
            flow.timings = timings;
            results.push((n, nt, per, steps_per_tau));
            let t = flow.timings;
            let share = |x: f64| format!("{:.1}%", 100.0 * x / t.total());
            let base = *single.get_or_insert(per);
            println!(
                "{:>6} {:>7} {:>12.1} {:>8.2} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
                format!("{n}^3"),
                nt,
                per,
                base / per,
                share(t.poisson),
                share(t.advection),
                share(t.stress),
                share(t.closure),
                share(t.update),
                share(t.correction)
            );
        }
    }
    if peer_mode != "none" {
        side_by_side(&results);
    }
    if with_roofline {
        print_roofline(&results, &threads, repeat);
    }
}

/// Each figure against this machine's streaming bandwidth and the step's bytes per cell.
fn print_roofline(results: &[(usize, usize, f64, f64)], threads: &[usize], repeat: usize) {
    println!();
    let bytes = roofline::bytes_per_cell_step();
    println!("bytes an LES step streams per cell (lower bound, neighbours from cache): {bytes:.0}");
    for (what, arrays) in roofline::PASSES {
        println!("  {arrays:>5.0} arrays  {what}");
    }
    let mut dram = Vec::new();
    for &t in threads {
        // 3 x 128 MiB: far beyond any cache; 3 x 256 KiB: in the core's L2.
        let (big, small) = (roofline::triad(1 << 24, t, repeat), roofline::triad(1 << 15, t, repeat));
        println!("triad on {t} thread(s): {:.1} GB/s from DRAM, {:.1} GB/s in cache", big * 1e-9, small * 1e-9);
        dram.push((t, big));
    }
    println!("| cells | threads | ns/cell/step | streamed GB/s | of DRAM triad | ns/cell/step at the DRAM triad |");
    println!("|---|---|---|---|---|---|");
    for &(n, t, ns, _) in results {
        let Some(&(_, bw)) = dram.iter().find(|d| d.0 == t) else { continue };
        let rate = bytes / (ns * 1e-9);
        println!(
            "| {n}^3 | {t} | {ns:.1} | {:.2} | {:.0} % | {:.1} |",
            rate * 1e-9,
            100.0 * rate / bw,
            bytes / bw * 1e9
        );
    }
}

/// Steps per h/u* of OpenFOAM's channel395 as the harness ran it: its time step and viscosity
/// from the tutorial's own files, u* from its Re_tau = 395 and half-height 1.
fn openfoam_steps_per_tau() -> Option<f64> {
    let case = peers::peers_dir().join("channel395");
    let read = |rel: &str| std::fs::read_to_string(case.join(rel)).ok();
    let number = |text: &str, key: &str| -> Option<f64> {
        let l = text.lines().find(|l| l.split_whitespace().next() == Some(key))?;
        l.split_whitespace().filter_map(|w| w.trim_end_matches(';').parse::<f64>().ok()).last()
    };
    let dt = number(&read("system/controlDict")?, "deltaT")?;
    let nu = ["constant/transportProperties", "constant/physicalProperties", "constant/momentumTransport"]
        .iter()
        .find_map(|f| read(f).and_then(|t| number(&t, "nu")))?;
    let u_tau = 395.0 * nu;
    Some(1.0 / u_tau / dt)
}

/// saltus's cost beside OpenFOAM's, per cell-step and per unit of simulated time.
fn side_by_side(results: &[(usize, usize, f64, f64)]) {
    println!();
    let Some(p) = peers::load() else {
        println!("no peer figures (run `python3 ../shared/peers/run.py`, or this benchmark with --peers run)");
        return;
    };
    println!("{}", p.sitting());
    let Some(of_rate) =
        p.rows.iter().find(|r| r.code == "openfoam" && r.workload == "channel395_les").map(|r| (r.size, r.per_second))
    else {
        println!("peers.csv holds no OpenFOAM figure");
        return;
    };
    let of_ns = 1e9 / of_rate.1;
    let of_tau = openfoam_steps_per_tau();
    println!(
        "OpenFOAM pimpleFoam channel395 (LES, WALE, {} cells, Re_tau 395): {of_ns:.0} ns per cell-step; {}",
        of_rate.0,
        of_tau.map_or("its step per h/u* unknown (tutorial files not found)".to_string(), |s| format!(
            "{s:.0} steps per h/u*, {:.2} core-s per h/u* per 1e6 cells",
            s * of_ns * 1e-9 * 1e6
        ))
    );
    println!(
        "| cells | threads | ns/cell/step | vs OpenFOAM per cell-step | steps per h/u* (CFL 0.9) | core-s per h/u* per 1e6 cells | vs OpenFOAM per h/u* |"
    );
    println!("|---|---|---|---|---|---|---|");
    for &(n, threads, ns, steps_tau) in results {
        let per_tau = steps_tau * ns * 1e-9 * 1e6 * threads as f64;
        let vs_tau =
            of_tau.map_or("–".to_string(), |s| format!("{:.2}x", s * of_ns / (steps_tau * ns * threads as f64)));
        println!("| {n}^3 | {threads} | {ns:.1} | {:.1}x | {steps_tau:.0} | {per_tau:.2} | {vs_tau} |", of_ns / ns);
    }
}
