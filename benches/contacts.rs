//! DEM contact throughput on the LIGGGHTS comparison workload: N monodisperse spheres
//! (d = 1 mm, rho = 2650) on a simple cubic lattice of spacing 1.2 d jittered by +-0.09 d (seeded),
//! periodic in x and y, a floor wall, gravity 9.81; Hertz + tangential history, E = 5e6 Pa,
//! nu = 0.25, e = 0.95, mu = 0.9, dt = 1e-5 s. "collapse" starts from the lattice, "bed" from the
//! settled state. Prints particle-steps per second and where the time goes, then a table beside
//! LIGGGHTS and LAMMPS with their ratios.
//!
//! Run: `cargo bench --bench contacts -- [N ...] [--steps S] [--threads 1,2] [--detection cells,rapier]
//! [--skin 0.2] [--repeat R] [--peers csv|run|interleave|none] [--collapse-only]` (defaults: N =
//! 1000 10000 50000, S = 5000, one thread, both detectors, skin 0.2 of the diameter, each figure
//! the fastest of R = 3 runs, peers read from `target/peers/peers.csv`; `--peers run` runs their
//! harness first, in this invocation; `--peers interleave` runs it once before each of the R
//! rounds, each round one run of every saltus workload, and takes the fastest of each code's R
//! runs: a slow spell of a shared machine then slows one run of every code, not all of one).
//! Where the harness has written the peers' initial states (`target/peers/data.N<N>`, the jittered
//! lattice, and `bed.N<N>`, the bed LAMMPS settled), both workloads start from them, so both codes
//! run the same grains; otherwise from saltus's own lattice, settled by each detector.

use saltus::systems::contacts::{CellList, ContactModel};
use saltus::systems::run::Simulation;
use saltus::systems::stage_times::StageTimes;
use std::time::Instant;

#[path = "support/dem_scene.rs"]
mod dem_scene;
#[path = "support/peers.rs"]
mod peers;
use dem_scene::{case, case_from_state};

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

/// Particle-steps per wall-second of one measured run (the figure the peers report: their loop
/// time is wall-clock).
#[derive(Clone, Copy)]
struct Rate {
    wall: f64,
}

fn measure(sim: &mut Simulation, steps: u64, label: &str, n: usize, threads: usize) -> Rate {
    sim.world_mut().resource_mut::<ContactModel>().threads = threads;
    sim.world_mut().insert_resource(StageTimes::default());
    let builds = |sim: &Simulation| sim.world().get_resource::<CellList>().map(|c| c.builds);
    let builds_before = builds(sim);
    let (w0, c0) = (Instant::now(), cpu_seconds());
    // Inside the step's pool, as a run steps (`Simulation::run`).
    sim.in_step_pool(|sim| {
        for _ in 0..steps {
            if let Some(f) = sim.step_once() {
                panic!("{label}: {f:?}");
            }
        }
    });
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
    Rate { wall: per_wall }
}

/// The fastest of several runs, by wall-clock rate.
fn fastest(a: Option<Rate>, b: Rate) -> Option<Rate> {
    Some(match a {
        Some(a) if a.wall >= b.wall => a,
        _ => b,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut steps = 5000u64;
    let mut thread_counts = vec![1usize];
    let mut detections = vec!["cells".to_string(), "rapier".to_string()];
    let mut skins = vec![0.2f64];
    let mut repeat = 3usize;
    let mut peer_mode = "csv".to_string();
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
                it.next().map(|s| s.split(',').map(str::to_string).collect()).expect("--detection cells,rapier");
        } else if a == "--repeat" {
            repeat = it.next().and_then(|s| s.parse().ok()).filter(|&r| r > 0).expect("--repeat R (1 or more)");
        } else if a == "--peers" {
            peer_mode = it
                .next()
                .cloned()
                .filter(|m| ["csv", "run", "interleave", "none"].contains(&m.as_str()))
                .expect("--peers csv|run|interleave|none");
        } else if let Ok(n) = a.parse::<usize>() {
            sizes.push(n);
        }
    }
    if sizes.is_empty() {
        sizes = vec![1000, 10_000, 50_000];
    }
    let harness = |repeat: usize| {
        let mut a = vec!["--dem".to_string()];
        a.extend(sizes.iter().map(|n| n.to_string()));
        a.extend(["--steps".to_string(), steps.to_string(), "--repeat".to_string(), repeat.to_string()]);
        if let Err(e) = peers::run_harness(&a) {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let interleave = peer_mode == "interleave";
    if peer_mode == "run" {
        harness(repeat);
    }
    println!(
        "saltus DEM benchmark, {steps} steps per workload, threads {thread_counts:?}, detection {detections:?}, skin {skins:?}, fastest of {repeat} runs{}; {}",
        if interleave { ", each round after one run of each peer's" } else { "" },
        peers::cpu_model()
    );
    // Each workload's cases, read once: the collapse (from the peers' lattice where the harness
    // wrote one) and, where it wrote one and the bed is run, the peers' settled bed. On a machine
    // where the harness has not run yet, an interleaved sitting runs it first (as its first
    // round's peer run), so that both codes start from the same grains.
    let dir = peers::peers_dir();
    let harness_first = interleave && sizes.iter().any(|n| !dir.join(format!("data.N{n}")).exists());
    if harness_first {
        harness(1);
    }
    let mut runs = Vec::new();
    for &n_asked in &sizes {
        for d in &detections {
            for &skin in &skins {
                let from_peers = case_from_state(&dir.join(format!("data.N{n_asked}")), d, skin);
                let collapse_from = if from_peers.is_some() {
                    format!("the peers' lattice, target/peers/data.N{n_asked}")
                } else {
                    "saltus's own lattice".into()
                };
                let c = from_peers.unwrap_or_else(|| case(n_asked, d, skin));
                let bed =
                    if collapse_only { None } else { case_from_state(&dir.join(format!("bed.N{n_asked}")), d, skin) };
                runs.push((n_asked, d.as_str(), skin, c, collapse_from, bed));
            }
        }
    }
    // Each round runs every workload once (after the peers, when interleaved), so that a slow
    // spell of this shared machine slows one run of each, not every run of one.
    let mut results: Vec<(&str, usize, String, usize, Rate)> = Vec::new();
    let mut best_peers: Option<peers::Peers> = None;
    let mut settled: Vec<Option<Simulation>> = runs.iter().map(|_| None).collect();
    let mut keep = |workload: &'static str, n: usize, detection: &str, t: usize, rate: Rate| match results
        .iter_mut()
        .find(|r| r.0 == workload && r.1 == n && r.2 == detection && r.3 == t)
    {
        Some(r) => r.4 = fastest(Some(r.4), rate).expect("a rate"),
        None => results.push((workload, n, detection.to_string(), t, rate)),
    };
    for round in 0..repeat {
        if interleave {
            if !(round == 0 && harness_first) {
                harness(1);
            }
            let now = peers::load();
            best_peers = match (best_peers, now) {
                (Some(mut b), Some(p)) => {
                    b.keep_fastest(p);
                    Some(b)
                }
                (b, p) => b.or(p),
            };
        }
        println!("round {} of {repeat}", round + 1);
        for (k, (n_asked, detection, skin, c, collapse_from, bed)) in runs.iter().enumerate() {
            let detection = *detection;
            println!("detection {detection}, skin {skin} D");
            println!("collapse from {collapse_from}");
            let n = c.grains().len();
            let mut settling = None;
            for &t in &thread_counts {
                let mut sim = Simulation::new(c, None).unwrap();
                println!("candidate pairs at start: {}", pair_count(&sim));
                keep("collapse", n, detection, t, measure(&mut sim, steps, "collapse", n, t));
                println!("candidate pairs after the collapse: {}", pair_count(&sim));
                settling.get_or_insert(sim);
            }
            if collapse_only {
                continue;
            }
            let mut sim = match (bed, settled[k].take()) {
                (Some(b), _) => {
                    println!("bed from the peers' settled bed, target/peers/bed.N{n_asked}");
                    Simulation::new(b, None).unwrap()
                }
                (None, Some(sim)) => sim,
                (None, None) => {
                    // Settle until still (40000 steps from the lattice in all); the bed is then
                    // at rest, so each run sees the same work.
                    println!("bed settled by saltus from its own lattice");
                    let mut sim = settling.expect("at least one thread count");
                    sim.world_mut().resource_mut::<ContactModel>().threads = *thread_counts.iter().max().unwrap();
                    for _ in 0..(40_000u64.saturating_sub(steps)) {
                        sim.step_once();
                    }
                    sim
                }
            };
            println!("candidate pairs in the bed: {}", pair_count(&sim));
            for &t in &thread_counts {
                if let Some(b) = bed {
                    sim = Simulation::new(b, None).unwrap();
                }
                keep("bed", n, detection, t, measure(&mut sim, steps, "bed", n, t));
            }
            if bed.is_none() {
                settled[k] = Some(sim);
            }
        }
    }
    let peers = match peer_mode.as_str() {
        "none" => None,
        "interleave" => best_peers,
        _ => peers::load(),
    };
    side_by_side(&results, &sizes, peers, interleave.then_some(repeat));
}

/// The table beside the peers: saltus's fastest wall-clock rate per detector and thread count,
/// LIGGGHTS's and LAMMPS's, and the ratios.
fn side_by_side(
    results: &[(&str, usize, String, usize, Rate)],
    sizes: &[usize],
    peers: Option<peers::Peers>,
    rounds: Option<usize>,
) {
    println!();
    match (&peers, rounds) {
        (Some(_), Some(r)) => {
            println!("peers measured in this run, interleaved with saltus's: the fastest of {r} rounds each")
        }
        (Some(p), None) => println!("{}", p.sitting()),
        (None, _) => {
            println!("no peer figures (run `python3 ../shared/peers/run.py`, or this benchmark with --peers run)")
        }
    }
    println!(
        "| workload | N | saltus (detector, threads) | particle-steps/s | LIGGGHTS | LAMMPS | vs LIGGGHTS | vs LAMMPS | vs 1 thread |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (workload, n, detection, threads, rate) in results {
        let asked =
            sizes.iter().copied().find(|&s| s == *n).or_else(|| sizes.iter().copied().min_by_key(|&s| s.abs_diff(*n)));
        let peer = |code: &str| peers.as_ref().and_then(|p| p.get(code, workload, asked.unwrap_or(*n)));
        let (lig, lmp) = (peer("liggghts"), peer("lammps"));
        let fmt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3e}"));
        let ratio = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{:.2}x", rate.wall / v));
        let one = results
            .iter()
            .find(|r| r.0 == *workload && r.1 == *n && r.2 == *detection && r.3 == 1)
            .map_or("–".to_string(), |r| format!("{:.2}x", rate.wall / r.4.wall));
        println!(
            "| {workload} | {n} | {detection}, {threads} | {:.3e} | {} | {} | {} | {} | {one} |",
            rate.wall,
            fmt(lig),
            fmt(lmp),
            ratio(lig),
            ratio(lmp)
        );
    }
}

fn pair_count(sim: &Simulation) -> usize {
    saltus::systems::contacts::detector(sim.world()).map_or(0, |d| d.candidates().len())
}
