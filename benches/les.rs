//! Cost of one LES step: nanoseconds per cell per time step on a turbulent-like field, for the
//! grids given on the command line (default 32 64 128), with the share of each part.
//! `cargo bench --bench les -- 32 64 128 [--steps N] [--threads 1,2] [--closure none|smagorinsky|wale]`
//! Per thread count it prints wall-clock ns per cell per step and its ratio to one thread.

use saltus::les::closures::WALE_CONSTANT;
use saltus::les::{ChannelFlow, Closure, Driving, Grid, Walls};
use saltus::rng::SplitMix64;
use std::f64::consts::PI;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut sizes = Vec::new();
    let mut steps = 20usize;
    let mut threads = vec![1usize];
    let mut closure = Closure::Wale { constant: WALE_CONSTANT };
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
            s => sizes.extend(s.parse::<usize>().ok()),
        }
    }
    if sizes.is_empty() {
        sizes = vec![32, 64, 128];
    }
    println!("closure {closure:?}, {steps} steps per grid (after 2 warm-up steps)");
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
            for _ in 0..2 {
                flow.step(dt);
            }
            flow.timings = Default::default();
            let begun = Instant::now();
            for _ in 0..steps {
                flow.step(dt);
            }
            let wall = begun.elapsed().as_secs_f64();
            let per = wall / (steps * grid.cells()) as f64 * 1e9;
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
}
