//! Basset quadratures: accuracy against the exact Maxey–Riley settling solution
//! ([`saltus::forces::basset::exact`]) and cost per
//! particle-step, for histories of 1e2 to 1e5 steps. Prints a table and writes
//! `target/bench-results/basset.csv`, `basset.svg` and `basset.png`.
//!
//! Run: `cargo bench --bench basset`

use saltus::case::{BassetSpec, Case};
use saltus::derived::{added_mass_response_time, stokes_response_time};
use saltus::forces::basset::{BassetHistory, BassetKernel, BassetMethod};
use saltus::math::Vec3;
use saltus::plot::{Axis, Chart, Figure, Series};
use saltus::systems::run::Simulation;
use std::hint::black_box;
use std::time::Instant;

const D: f64 = 5e-4;
const RHO_P: f64 = 2650.0;
const RHO_F: f64 = 998.2;
const MU: f64 = 1.0016e-3;
/// Times of the comparison [t/tau_p] (those of the anchors' table, section 2).
const TIMES: [f64; 10] = [0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 1000.0];

fn case(method: BassetMethod, steps: usize, window: usize) -> Case {
    let mut c = Case::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/maxey_riley_basset.toml")))
        .unwrap();
    let nu = MU / RHO_F;
    c.time.step = added_mass_response_time(D, RHO_P, RHO_F, nu, 0.5) / 50.0;
    c.time.end = c.time.step * steps as f64;
    c.time.output_interval = c.time.end;
    let grunwald = method != BassetMethod::WindowTail;
    c.forces.basset = Some(BassetSpec {
        method,
        history_steps: grunwald.then_some(steps as u64),
        window_steps: (!grunwald).then_some(window as u64),
        record_every: None,
    });
    c.validate().unwrap();
    c
}

/// Worst |u/u_t - exact| over the anchor times the run reaches.
fn error(c: &Case) -> f64 {
    let nu = MU / RHO_F;
    let tau_p = stokes_response_time(D, RHO_P, RHO_F, nu);
    let u_t = (RHO_P - RHO_F) * 9.81 * D * D / (18.0 * MU);
    let mut sim = Simulation::new(c, None).unwrap();
    let mut hist = vec![(0.0, 0.0)];
    for _ in 0..sim.total_steps() {
        sim.step_once();
        hist.push((sim.clock().time, -sim.particles()[0].velocity.z / u_t));
    }
    // The exact solution at this grain's density ratio (the anchors' table is for R = 2.65
    // exactly, up to 2.4e-4 below it).
    let exact = saltus::forces::basset::exact::LinearMaxeyRiley::sphere(D, RHO_P, RHO_F, MU, 0.5);
    let mut worst: f64 = 0.0;
    for s in TIMES {
        let t = s * tau_p;
        let want = exact.from_rest(t);
        let i = (t / c.time.step).floor() as usize;
        if i + 1 >= hist.len() {
            break;
        }
        let ((t0, u0), (t1, u1)) = (hist[i], hist[i + 1]);
        worst = worst.max((u0 + (u1 - u0) * (t - t0) / (t1 - t0) - want).abs());
    }
    worst
}

/// Seconds per particle-step of recording a slip and evaluating the history integral, with
/// `steps` of history already held.
fn cost(method: BassetMethod, steps: usize, window: usize, h: f64) -> (f64, usize) {
    let length = if method == BassetMethod::WindowTail { window } else { steps };
    let k = BassetKernel::new(method, h, length);
    let mut hist = BassetHistory::default();
    // A bounded, ever-changing slip: values neither vanish nor grow with the history length.
    let slip = |j: usize| Vec3::new((j as f64 * 1e-3).sin(), (j as f64 * 7e-4).cos(), 0.0);
    for j in 0..steps {
        hist.record(&k, slip(j));
    }
    let reps = (20_000_000 / length.max(1)).clamp(200, 200_000);
    let mut best = f64::MAX;
    let mut j0 = steps;
    // Best of three: the machine is shared, and the minimum is the least disturbed estimate.
    for _ in 0..3 {
        let start = Instant::now();
        let mut acc = Vec3::zeros();
        for j in 0..reps {
            hist.record(&k, slip(j0 + j));
            acc += hist.explicit_integral(&k);
        }
        black_box(acc);
        best = best.min(start.elapsed().as_secs_f64() / reps as f64);
        j0 += reps;
    }
    (best, hist.heap_bytes())
}

fn main() {
    let window = 64;
    let methods = [BassetMethod::GrunwaldStirling, BassetMethod::GrunwaldExact, BassetMethod::WindowTail];
    let lengths = [100usize, 1_000, 10_000, 100_000];
    let h = case(BassetMethod::WindowTail, 1, window).time.step;
    println!(
        "Basset quadratures, Maxey–Riley settling (R = 2.6548, C_m = 0.5, against the exact solution), dt = tau_A/50, window_tail window {window} steps"
    );
    println!("{:<18} {:>8} {:>14} {:>16} {:>12}", "method", "steps", "max |du|/u_t", "ns/particle-step", "bytes");
    let mut csv = String::from("method,history_steps,max_error_over_u_t,ns_per_particle_step,history_bytes\n");
    let mut err_series = Vec::new();
    let mut cost_series = Vec::new();
    let mut window_costs = Vec::new();
    for m in methods {
        let (mut e_pts, mut c_pts) = (Vec::new(), Vec::new());
        for &n in &lengths {
            let e = error(&case(m, n, window));
            let (secs, bytes) = cost(m, n, window, h);
            let ns = secs * 1e9;
            println!("{:<18} {n:>8} {e:>14.3e} {ns:>16.1} {bytes:>12}", format!("{m:?}"));
            csv += &format!("{m:?},{n},{e:.6e},{ns:.3},{bytes}\n");
            e_pts.push((n as f64, e));
            c_pts.push((n as f64, ns));
            if m == BassetMethod::WindowTail {
                window_costs.push(ns);
            }
        }
        err_series.push(Series::measured(format!("{m:?}"), e_pts.into_iter().map(|(n, e)| (n, e, 0.0))).joined());
        cost_series.push(Series::measured(format!("{m:?}"), c_pts.into_iter().map(|(n, c)| (n, c, 0.0))).joined());
    }
    let ratio = window_costs.last().unwrap() / window_costs.first().unwrap();
    println!("window_tail cost at 1e5 steps / at 1e2 steps: {ratio:.3} (goal <= 1.2)");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench-results");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("basset.csv"), csv).unwrap();
    // One run per point: the error is exact (no sampling) and the cost a single timing.
    let chart = |title: &str, y: &str, series: Vec<Series>| {
        series.into_iter().fold(Chart::new(title, Axis::log("history steps"), Axis::log(y)), Chart::with)
    };
    let errors = chart("Error against exact settling", "max |u - u_exact| / u_t", err_series);
    let costs = chart("Cost", "ns per particle-step", cost_series);
    let figure = Figure::row(&[&errors, &costs]);
    std::fs::write(dir.join("basset.svg"), figure.svg()).unwrap();
    std::fs::write(dir.join("basset.png"), figure.png().expect("plot")).unwrap();
    println!("wrote {}/basset.csv, basset.svg and basset.png", dir.display());
}
