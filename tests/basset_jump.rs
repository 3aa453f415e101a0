//! The Basset history after a jump in slip: an impulsive start (a grain given slip in still
//! water, no gravity; Stokes drag, added mass and Basset) against the exact solution of the
//! linear Maxey–Riley equation ([`saltus::forces::basset::exact`]).

mod common;
use common::*;
use saltus::case::{BassetSpec, Case};
use saltus::forces::basset::BassetMethod;
use saltus::forces::basset::exact::LinearMaxeyRiley;
use saltus::systems::run::Simulation;

const D: f64 = 5e-4;
const RHO_P: f64 = 2650.0;
const RHO_F: f64 = 998.2;
const MU: f64 = 1.0016e-3;
/// Initial slip [m/s]: Re_p = 5e-4, well inside Stokes drag (the law is Stokes anyway).
const U0: f64 = 1e-3;
const METHODS: [BassetMethod; 3] =
    [BassetMethod::GrunwaldExact, BassetMethod::GrunwaldStirling, BassetMethod::WindowTail];

fn exact() -> LinearMaxeyRiley {
    LinearMaxeyRiley::sphere(D, RHO_P, RHO_F, MU, 0.5)
}

/// The impulsive start with `method` at `dt = tau_A / per_tau` up to `end` tau_A.
fn impulsive_case(method: BassetMethod, per_tau: f64, end: f64) -> Case {
    let mut c = settling_case();
    c.gravity = [0.0; 3];
    c.forces.buoyancy_gravity = None;
    c.forces.drag = Some(saltus::case::DragSpec { law: saltus::forces::drag::DragLaw::Stokes });
    c.particles.grains[0].velocity = [U0, 0.0, 0.0];
    let tau = exact().response_time();
    c.time.step = tau / per_tau;
    c.time.end = end * tau;
    c.time.output_interval = c.time.end;
    let steps = (end * per_tau).ceil() as u64 + 2;
    c.forces.basset = Some(BassetSpec {
        method,
        history_steps: (method != BassetMethod::WindowTail).then_some(steps),
        window_steps: (method == BassetMethod::WindowTail).then_some(64),
        record_every: None,
    });
    c.validate().expect("the impulsive start is a valid case");
    c
}

/// u_x(t)/U0 after each step: (t/tau_A, u/U0).
fn response(case: &Case) -> Vec<(f64, f64)> {
    let tau = exact().response_time();
    let mut sim = Simulation::new(case, None).expect("simulation builds");
    let mut out = vec![];
    for _ in 0..sim.total_steps() {
        assert!(sim.step_once().is_none(), "step faulted");
        out.push((sim.clock().time / tau, sim.particles()[0].velocity.x / U0));
    }
    out
}

/// u/U0 at `s` tau_A, linearly interpolated.
fn at(h: &[(f64, f64)], s: f64) -> f64 {
    let i = h.iter().position(|p| p.0 >= s - 1e-12).expect("reached");
    if i == 0 || (h[i].0 - s).abs() < 1e-12 {
        return h[i].1;
    }
    let (a, b) = (h[i - 1], h[i]);
    a.1 + (b.1 - a.1) * (s - a.0) / (b.0 - a.0)
}

/// The impulsive start with `method` at `dt = tau_A / per_tau` up to `end` tau_A, the window
/// (window_tail) or history (Grünwald) `length` steps.
fn case_with(method: BassetMethod, per_tau: f64, end: f64, length: u64) -> Case {
    let mut c = impulsive_case(method, per_tau, end);
    c.forces.basset = Some(BassetSpec {
        method,
        history_steps: (method != BassetMethod::WindowTail).then_some(length),
        window_steps: (method == BassetMethod::WindowTail).then_some(length),
        record_every: None,
    });
    c.validate().expect("valid");
    c
}

/// Largest |u - u_exact| / U0 over the steps up to `end` tau_A.
fn worst(method: BassetMethod, per_tau: f64, end: f64, length: u64) -> f64 {
    let p = exact();
    let tau = p.response_time();
    response(&case_with(method, per_tau, end, length))
        .iter()
        .map(|(s, u)| (u - p.impulsive(s * tau)).abs())
        .fold(0.0, f64::max)
}

/// Largest error over t <= 2 tau_A at dt = tau_A/25 .. tau_A/400, the whole history kept
/// (window = history), printed as a table; returns the errors.
fn convergence(method: BassetMethod) -> Vec<f64> {
    let steps = [25.0, 50.0, 100.0, 200.0, 400.0];
    let errors: Vec<f64> = steps.iter().map(|&per| worst(method, per, 2.0, 1000)).collect();
    println!("{method:?}: max |u - u_exact|/U0 over t <= 2 tau_A");
    for (i, (per, e)) in steps.iter().zip(&errors).enumerate() {
        let order = (i > 0).then(|| (errors[i - 1] / e).log2());
        println!("  dt = tau_A/{per:<4} {e:.3e}  order {}", order.map_or("-".into(), |o| format!("{o:.2}")));
    }
    errors
}

#[test]
fn impulsive_start_converges_at_first_order_with_grunwald_exact_and_window_tail() {
    // Before the initial-slip term was integrated exactly over each step, all three methods
    // converged at order 0.45 (11 % at tau_A/25, 3.3 % at tau_A/400).
    for method in [BassetMethod::GrunwaldExact, BassetMethod::WindowTail] {
        let e = convergence(method);
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 0.93, "{method:?}: order {order:.2} ({:.3e} -> {:.3e})", w[0], w[1]);
        }
        assert!(e[1] < 0.01, "{method:?} at tau_A/50: {:.3e} of U0", e[1]);
    }
}

#[test]
fn grunwald_stirling_after_a_jump_is_held_to_order_one_half_by_its_own_weights() {
    // The jump's error is gone (8.2 % of U0 at tau_A/50 before), but the Stirling weights of
    // supplement eq. 21 are wrong by O(1/k) and leave their N^-1/2 (anchors section 3) once the
    // time-level error is small: order 1 at coarse steps, 1/2 at fine ones.
    let e = convergence(BassetMethod::GrunwaldStirling);
    assert!(e[1] < 0.01, "at tau_A/50: {:.3e}", e[1]);
    let fine = (e[3] / e[4]).log2();
    assert!((0.35..0.75).contains(&fine), "order {fine:.2} between tau_A/200 and tau_A/400");
}

#[test]
fn impulsive_start_holds_the_late_decay_within_2_5_percent_at_1_5_and_50_tau_a() {
    // At 50 tau_A the grain moves at 1e-3 U0, the t^-3/2 tail of the history. window_tail with
    // its default 64-step window carries the old history, the jump included, through its fitted
    // exponentials (390 windows back at tau_A/500); before the jump was carried with them its
    // velocity there had the wrong sign (-104 %).
    let p = exact();
    let tau = p.response_time();
    for method in METHODS {
        for per in [50.0, 500.0] {
            let length = if method == BassetMethod::WindowTail { 64 } else { 50 * per as u64 + 2 };
            let h = response(&case_with(method, per, 50.0, length));
            for s in [1.0, 5.0, 50.0] {
                let (got, want) = (at(&h, s), p.impulsive(s * tau));
                println!(
                    "{method:?} dt = tau_A/{per}: u/U0 at {s} tau_A {got:.5e}, exact {want:.5e} ({:+.2} %)",
                    100.0 * (got / want - 1.0)
                );
                assert!((got / want - 1.0).abs() < 0.025, "{method:?} tau_A/{per} t = {s} tau_A: {got:e} vs {want:e}");
            }
        }
    }
}

#[test]
fn the_history_steps_with_the_dem_step_when_the_fluid_step_is_subdivided() {
    // The history records once per particle (DEM) step, so its weights must be built for that
    // step, not for the fluid step that groups `dem_substeps` of them. Still fluid: the same
    // DEM step with and without substeps gives the same motion.
    let p = exact();
    let tau = p.response_time();
    for method in METHODS {
        let single = case_with(method, 100.0, 5.0, if method == BassetMethod::WindowTail { 64 } else { 1000 });
        let mut grouped = single.clone();
        grouped.time.dem_substeps = 10;
        grouped.time.step = 10.0 * single.time.step;
        grouped.time.output_interval = grouped.time.step;
        grouped.validate().unwrap();
        let (a, b) = (response(&single), response(&grouped));
        assert_eq!(a.len(), b.len());
        let worst = a.iter().zip(&b).map(|(x, y)| (x.1 - y.1).abs()).fold(0.0, f64::max);
        let at5 = at(&b, 5.0) / p.impulsive(5.0 * tau) - 1.0;
        println!(
            "{method:?}: 10 substeps vs 1: max |du|/U0 = {worst:.2e}; at 5 tau_A {:+.3} % from exact",
            100.0 * at5
        );
        assert!(worst < 1e-12, "{method:?}: {worst:e}");
        assert!(at5.abs() < 0.02, "{method:?}: {at5}");
    }
}

#[test]
fn recording_every_ten_steps_holds_the_impulsive_start_and_most_of_a_wet_rebounds_history() {
    // Impulsive start at dt = tau_A/500 with the history recorded every 10 steps (so at
    // tau_A/50): held between records, it stays within 1 % of the exact solution at 1 and 5 tau_A.
    let p = exact();
    let tau = p.response_time();
    let mut sparse = case_with(BassetMethod::WindowTail, 500.0, 5.0, 64);
    sparse.forces.basset.as_mut().unwrap().record_every = Some(10);
    let h = response(&sparse);
    for s in [1.0, 5.0] {
        let err = at(&h, s) / p.impulsive(s * tau) - 1.0;
        println!("record_every 10 at tau_A/500: u at {s} tau_A {:+.3} % from exact", 100.0 * err);
        assert!(err.abs() < 0.01, "{err}");
    }
    // A wet rebound (cases/wet_impact.toml): the history changes e by 2.2 % (Basset off:
    // 0.9097 against 0.8905); recorded every 10 DEM steps of a 26-step contact it keeps that
    // change to 11 % (asserted: 15 %), e to 0.24 %.
    let rebound = |every: u64, basset: bool| {
        let mut c = saltus::case::Case::load(&repo_path("cases/wet_impact.toml")).unwrap();
        if basset {
            c.forces.basset.as_mut().unwrap().record_every = Some(every);
        } else {
            c.forces.basset = None;
        }
        let mut sim = Simulation::new(&c, None).unwrap();
        let r = 0.5 * c.grains()[0].diameter;
        let (mut before, mut touched) = (0.0, false);
        for _ in 0..sim.total_steps() {
            let v = sim.particles()[0].velocity.z;
            assert!(sim.step_once().is_none());
            let gap = sim.particles()[0].position.z - r;
            if !touched && gap < 0.0 {
                (before, touched) = (v, true);
            } else if touched && gap >= 0.0 {
                return -sim.particles()[0].velocity.z / before;
            }
        }
        panic!("no rebound");
    };
    let (every, sparse, none) = (rebound(1, true), rebound(10, true), rebound(1, false));
    println!("wet rebound: e = {every:.5} recording every step, {sparse:.5} every 10, {none:.5} without Basset");
    assert!((none - every) / every > 0.01, "the history matters to this rebound");
    assert!((sparse - every).abs() < 0.15 * (none - every).abs(), "{sparse} vs {every}");
}

#[test]
fn holding_stokes_drag_over_ten_steps_leaves_the_impulsive_start_unchanged() {
    // The impulsive start at dt = tau_A/500, the history recorded every 10 steps, with the fluid
    // forces held over those 10 steps too (the fluid step 10 DEM steps): Stokes drag's
    // coefficient does not depend on the slip, so holding it is exact, and the run is the one
    // with nothing held, to round-off, within 1 % of the exact solution at 1 and 5 tau_A.
    let p = exact();
    let tau = p.response_time();
    let mut sparse = case_with(BassetMethod::WindowTail, 500.0, 5.0, 64);
    sparse.forces.basset.as_mut().unwrap().record_every = Some(10);
    let mut held = sparse.clone();
    held.time.step *= 10.0;
    held.time.dem_substeps = 10;
    held.time.coupling_substeps = 10;
    held.validate().unwrap();
    let (a, b) = (response(&sparse), response(&held));
    let worst = a.iter().zip(&b).map(|(x, y)| (x.1 - y.1).abs()).fold(0.0, f64::max);
    println!("held over 10 steps against nothing held: max |du|/U0 = {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
    for s in [1.0, 5.0] {
        let err = at(&b, s) / p.impulsive(s * tau) - 1.0;
        println!("held over 10 steps at tau_A/500: u at {s} tau_A {:+.3} % from exact", 100.0 * err);
        assert!(err.abs() < 0.01, "{err}");
    }
}
