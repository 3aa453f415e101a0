//! DEM contact throughput on the LIGGGHTS comparison workload: N monodisperse spheres
//! (d = 1 mm, rho = 2650) on a simple cubic lattice of spacing 1.2 d jittered by +-0.09 d (seeded),
//! periodic in x and y, a floor wall, gravity 9.81; Hertz + tangential history, E = 5e6 Pa,
//! nu = 0.25, e = 0.95, mu = 0.9, dt = 1e-5 s. "collapse" starts from the lattice, "bed" from the
//! settled state. Prints particle-steps per CPU-second and where the time goes.
//!
//! Run: `cargo bench --bench contacts -- [N ...] [--steps S] [--threads 1,2] [--detection rapier,cells]
//! [--skin 0.2] [--collapse-only]` (defaults: N = 1000 10000 50000, S = 5000, one thread, both
//! detectors, skin 0.2 of the diameter).
//! With several thread counts the collapse runs from the lattice at each, and the bed at each in
//! turn from the same settled state; each detector settles its own bed.

use saltus::case::Case;
use saltus::systems::contacts::{CellList, ContactModel};
use saltus::systems::run::Simulation;
use saltus::systems::stage_times::StageTimes;
use std::time::Instant;

fn case(n: usize, detection: &str, skin: f64) -> Case {
    let side = (n as f64).cbrt().round() as u32;
    let (nx, ny) = (side, side);
    let nz = (n as u32).div_ceil(nx * ny);
    let d = 1e-3;
    let s = 1.2 * d;
    let text = format!(
        r#"
name = "bench"
gravity = [0.0, 0.0, -9.81]
[forces.buoyancy_gravity]
[contacts]
youngs_modulus = 5.0e6
poisson_ratio = 0.25
restitution = 0.95
friction = 0.9
detection = "{detection}"
skin = {skin}
[[walls]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[domain]
periodic_x = [0.0, {lx:e}]
periodic_y = [0.0, {ly:e}]
[particles.lattice]
counts = [{nx}, {ny}, {nz}]
spacing = {s:e}
origin = [{h:e}, {h:e}, {h:e}]
jitter = {j:e}
seed = 1
diameter = {d:e}
density = 2650.0
[time]
step = 1.0e-5
end = 1.0
output_interval = 1.0
"#,
        lx = nx as f64 * s,
        ly = ny as f64 * s,
        h = 0.5 * s,
        j = 0.09 * d
    );
    Case::from_toml_str(&text, "bench").unwrap()
}

fn cpu_seconds() -> f64 {
    // user + system time of this process, from /proc (Linux); wall time elsewhere.
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let f: Vec<&str> = s.rsplit(')').next()?.split_whitespace().collect();
            let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
            Some(ticks / 100.0)
        })
        .unwrap_or(0.0)
}

fn measure(sim: &mut Simulation, steps: u64, label: &str, n: usize, threads: usize) {
    sim.world_mut().resource_mut::<ContactModel>().threads = threads;
    sim.world_mut().insert_resource(StageTimes::default());
    let builds = |sim: &Simulation| sim.world().get_resource::<CellList>().map(|c| c.builds);
    let builds_before = builds(sim);
    let (w0, c0) = (Instant::now(), cpu_seconds());
    for _ in 0..steps {
        if let Some(f) = sim.step_once() {
            panic!("{label}: {f:?}");
        }
    }
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    let t = sim.world().resource::<StageTimes>().clone();
    let ps = (n as f64 * steps as f64) / cpu.max(1e-9);
    let total = t.total().max(1e-12);
    let per_wall = (n as f64 * steps as f64) / wall.max(1e-9);
    println!(
        "{label:<9} N = {n:>6}, {threads} thread(s): {ps:>10.3e} particle-steps per CPU-second, {per_wall:.3e} per wall-second ({wall:.1} s wall, {cpu:.1} s CPU); sync {:.0} %, detection {:.0} %, contact forces {:.0} %, integration {:.0} %, rest (other systems, ECS) {:.0} %",
        100.0 * t.sync / total,
        100.0 * t.detect / total,
        100.0 * t.forces / total,
        100.0 * t.integrate / total,
        100.0 * (total - t.sync - t.detect - t.forces - t.integrate).max(0.0) / total
    );
    if let (Some(a), Some(b)) = (builds_before, builds(sim)) {
        println!("cell-list builds: {} in {steps} steps", b - a);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut steps = 5000u64;
    let mut thread_counts = vec![1usize];
    let mut detections = vec!["rapier".to_string(), "cells".to_string()];
    let mut skins = vec![0.2f64];
    let collapse_only = args.iter().any(|a| a == "--collapse-only");
    let mut sizes = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--steps" {
            steps = it.next().and_then(|s| s.parse().ok()).expect("--steps S");
        } else if a == "--threads" {
            thread_counts = it
                .next()
                .map(|s| s.split(',').map(|t| t.parse().expect("--threads 1,2")).collect())
                .expect("--threads 1,2");
        } else if a == "--skin" {
            skins =
                it.next().map(|s| s.split(',').map(|t| t.parse().expect("--skin 0.2")).collect()).expect("--skin 0.2");
        } else if a == "--detection" {
            detections =
                it.next().map(|s| s.split(',').map(str::to_string).collect()).expect("--detection rapier,cells");
        } else if let Ok(n) = a.parse::<usize>() {
            sizes.push(n);
        }
    }
    if sizes.is_empty() {
        sizes = vec![1000, 10_000, 50_000];
    }
    println!(
        "saltus DEM benchmark, {steps} steps per workload, threads {thread_counts:?}, detection {detections:?}, skin {skins:?}"
    );
    let mut runs = Vec::new();
    for &n in &sizes {
        for d in &detections {
            runs.extend(skins.iter().map(|&k| (n, d.as_str(), k)));
        }
    }
    for (n, detection, skin) in runs {
        println!("detection {detection}, skin {skin} D");
        let c = case(n, detection, skin);
        let n = c.grains().len();
        let mut settling = None;
        for &t in &thread_counts {
            let mut sim = Simulation::new(&c, None).unwrap();
            println!("candidate pairs at start: {}", pair_count(&sim));
            measure(&mut sim, steps, "collapse", n, t);
            println!("candidate pairs after the collapse: {}", pair_count(&sim));
            settling.get_or_insert(sim);
        }
        if collapse_only {
            continue;
        }
        // Settle until still (40000 steps from the lattice in all), then measure the bed at each
        // thread count in turn: it is at rest, so each sees the same work.
        let mut sim = settling.expect("at least one thread count");
        sim.world_mut().resource_mut::<ContactModel>().threads = *thread_counts.iter().max().unwrap();
        for _ in 0..(40_000u64.saturating_sub(steps)) {
            sim.step_once();
        }
        println!("candidate pairs in the bed: {}", pair_count(&sim));
        for &t in &thread_counts {
            measure(&mut sim, steps, "bed", n, t);
        }
    }
}

fn pair_count(sim: &Simulation) -> usize {
    saltus::systems::contacts::detector(sim.world()).map_or(0, |d| d.candidates().len())
}
