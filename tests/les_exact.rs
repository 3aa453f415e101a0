//! Exact solutions of the channel solver (anchors section 5): Couette flow to round-off, laminar
//! Poiseuille flow converging at second order on uniform and stretched grids, and the decaying
//! two-dimensional Taylor–Green vortex (kinetic energy ~ exp(-4 nu t), second order in u and p).

use saltus::les::{ChannelFlow, Closure, Driving, Grid, Velocity, Wall, Walls};
use std::f64::consts::PI;

fn max_abs(a: impl Iterator<Item = f64>) -> f64 {
    a.map(f64::abs).fold(0.0, f64::max)
}

#[test]
fn couette_flow_is_steady_to_round_off() {
    let (h, top_speed, nu) = (0.02, 0.3, 1e-6);
    for stretch in [0.0, 2.0] {
        let grid = Grid::channel([8, 4, 24], [0.04, 0.02, h], stretch);
        let walls = Walls { bottom: Wall::RESTING, top: Wall::NoSlip { velocity: [top_speed, 0.0] } };
        let mut flow = ChannelFlow::new(grid.clone(), walls, Closure::None, Driving::None, nu);
        let exact: Vec<f64> = (0..grid.cells()).map(|c| top_speed * grid.z_centre(c / grid.plane()) / h).collect();
        flow.vel.u = exact.clone();
        let dt = flow.stable_dt(0.9);
        for _ in 0..500 {
            flow.step(dt);
        }
        let err = max_abs(flow.vel.u.iter().zip(&exact).map(|(a, b)| a - b)) / top_speed;
        let cross = max_abs(flow.vel.v.iter().chain(&flow.vel.w).copied()) / top_speed;
        println!(
            "Couette, stretch {stretch}: 500 steps, max |u - u_exact| / U = {err:.2e}, max |v|,|w| / U = {cross:.2e}"
        );
        assert!(err < 1e-13, "stretch {stretch}: {err}");
        assert!(cross < 1e-13, "stretch {stretch}: {cross}");
    }
}

/// Marches laminar closed-channel flow under a pressure gradient to its steady state and returns
/// the max error against `u = G z (H - z) / (2 nu)`, relative to the centreline value.
fn poiseuille_error(nz: usize, stretch: f64) -> f64 {
    let (h, nu, g_acc) = (1.0, 0.05, 0.4);
    let grid = Grid::channel([1, 1, nz], [1.0, 1.0, h], stretch);
    let exact: Vec<f64> = (0..nz).map(|k| g_acc * grid.z_centre(k) * (h - grid.z_centre(k)) / (2.0 * nu)).collect();
    let mut flow = ChannelFlow::new(grid, Walls::CLOSED, Closure::None, Driving::PressureGradient(g_acc), nu);
    flow.vel.u = exact.clone();
    let dt = flow.stable_dt(0.9);
    // The slowest mode decays as exp(-pi^2 nu t / h^2): 30 e-folds leave no transient.
    let steps = (30.0 * h * h / (PI * PI * nu) / dt).ceil() as usize;
    for _ in 0..steps {
        flow.step(dt);
    }
    let centre = g_acc * h * h / (8.0 * nu);
    max_abs(flow.vel.u.iter().zip(&exact).map(|(a, b)| a - b)) / centre
}

#[test]
fn laminar_poiseuille_flow_converges_at_second_order() {
    for stretch in [0.0, 1.5] {
        let errors: Vec<f64> = [8, 16, 32, 64].iter().map(|&n| poiseuille_error(n, stretch)).collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("Poiseuille, stretch {stretch}: errors {errors:.3?} (n_z = 8..64), orders {orders:.3?}");
        for p in &orders {
            assert!((p - 2.0).abs() < 0.1, "stretch {stretch}: orders {orders:?}");
        }
    }
}

struct TaylorGreen {
    u_err: f64,
    p_err: f64,
    energy_ratio: f64,
}

/// Runs the 2D Taylor–Green vortex `u = sin x cos y, v = -cos x sin y` on an n x n grid between
/// free-slip walls to t = 1 s and compares with the exact decay.
fn taylor_green(n: usize, nu: f64) -> TaylorGreen {
    let l = 2.0 * PI;
    let grid = Grid::channel([n, n, 1], [l, l, 1.0], 0.0);
    let walls = Walls { bottom: Wall::FreeSlip, top: Wall::FreeSlip };
    let mut flow = ChannelFlow::new(grid.clone(), walls, Closure::None, Driving::None, nu);
    let (dx, dy) = (grid.dx, grid.dy);
    let field = |t: f64| {
        let decay = (-2.0 * nu * t).exp();
        let mut v = Velocity::zeros(&grid);
        let mut p = vec![0.0; grid.cells()];
        for j in 0..n {
            for i in 0..n {
                let c = grid.idx(i, j, 0);
                let (xf, yc) = (i as f64 * dx, (j as f64 + 0.5) * dy);
                let (xc, yf) = ((i as f64 + 0.5) * dx, j as f64 * dy);
                v.u[c] = xf.sin() * yc.cos() * decay;
                v.v[c] = -xc.cos() * yf.sin() * decay;
                p[c] = 0.25 * ((2.0 * xc).cos() + (2.0 * ((j as f64 + 0.5) * dy)).cos()) * decay * decay;
            }
        }
        (v, p)
    };
    let energy = |v: &Velocity| v.u.iter().chain(&v.v).map(|x| x * x).sum::<f64>();
    let (v0, _) = field(0.0);
    flow.vel = v0.clone();
    let t_end = 1.0;
    // A small fixed step so that the time error is far below the spatial one.
    let steps = (t_end / (0.1 * dx)).ceil() as usize;
    let dt = t_end / steps as f64;
    for _ in 0..steps {
        flow.step(dt);
    }
    let (ve, pe) = field(t_end);
    let u_err = max_abs(flow.vel.u.iter().zip(&ve.u).chain(flow.vel.v.iter().zip(&ve.v)).map(|(a, b)| a - b));
    let p_err = max_abs(flow.pressure.iter().zip(&pe).map(|(a, b)| a - b));
    let energy_ratio = energy(&flow.vel) / energy(&v0);
    TaylorGreen { u_err, p_err, energy_ratio }
}

#[test]
fn taylor_green_vortex_decays_as_exp_minus_4_nu_t_at_second_order() {
    let nu = 0.05;
    let runs: Vec<(usize, TaylorGreen)> = [16, 32, 64].iter().map(|&n| (n, taylor_green(n, nu))).collect();
    let exact_energy = (-4.0 * nu * 1.0f64).exp();
    println!("Taylor-Green, nu = {nu}, t = 1: exact KE ratio {exact_energy:.6}");
    for (n, r) in &runs {
        println!(
            "  n = {n:>3}: max |u - u_exact| = {:.3e}, max |p - p_exact| = {:.3e}, KE ratio {:.6} (rel. error {:.2e})",
            r.u_err,
            r.p_err,
            r.energy_ratio,
            r.energy_ratio / exact_energy - 1.0
        );
    }
    for w in runs.windows(2) {
        let (a, b) = (&w[0].1, &w[1].1);
        let (ou, op) = ((a.u_err / b.u_err).log2(), (a.p_err / b.p_err).log2());
        let oe = ((a.energy_ratio / exact_energy - 1.0).abs() / (b.energy_ratio / exact_energy - 1.0).abs()).log2();
        println!("  order {} -> {}: u {ou:.3}, p {op:.3}, KE {oe:.3}", w[0].0, w[1].0);
        assert!(ou > 1.9 && op > 1.9 && oe > 1.9, "orders u {ou}, p {op}, KE {oe}");
    }
    let finest = &runs.last().unwrap().1;
    assert!((finest.energy_ratio / exact_energy - 1.0).abs() < 1e-3);
}

#[test]
fn inviscid_advection_conserves_kinetic_energy_to_the_time_error() {
    // With nu = 0 only the RK3 scheme changes the energy: its amplification factor on the
    // imaginary axis is 1 - (omega dt)^4 / 24 + ..., a drift of order dt^3 over a fixed time, so
    // halving dt must cut the drift by about 8.
    let drift = |steps: usize| {
        let n = 16;
        let grid = Grid::channel([n, n, 1], [2.0 * PI, 2.0 * PI, 1.0], 0.0);
        let walls = Walls { bottom: Wall::FreeSlip, top: Wall::FreeSlip };
        let mut flow = ChannelFlow::new(grid.clone(), walls, Closure::None, Driving::None, 0.0);
        let mut rng = saltus::rng::SplitMix64::new(3);
        for x in flow.vel.u.iter_mut().chain(flow.vel.v.iter_mut()) {
            *x = rng.uniform(-1.0, 1.0);
        }
        flow.step(1e-12); // projects the random field
        let e = |f: &ChannelFlow| f.vel.u.iter().chain(&f.vel.v).map(|x| x * x).sum::<f64>();
        let e0 = e(&flow);
        for _ in 0..steps {
            flow.step(0.5 / steps as f64);
        }
        (e(&flow) / e0 - 1.0).abs()
    };
    let (a, b) = (drift(100), drift(200));
    println!(
        "inviscid random field to t = 0.5: energy drift {a:.3e} (100 steps), {b:.3e} (200 steps), ratio {:.1}",
        a / b
    );
    assert!(a < 1e-4, "{a}");
    assert!(a / b > 7.5, "ratio {}", a / b);
}

#[test]
fn thread_count_does_not_change_a_bit_of_the_flow() {
    // Large enough (24576 cells) that the operators do split across threads.
    let grid = Grid::channel([32, 32, 24], [1.0, 0.8, 0.5], 1.4);
    let run = |threads: usize| {
        let closure = Closure::Wale { constant: saltus::les::closures::WALE_CONSTANT };
        let mut flow = ChannelFlow::new(grid.clone(), Walls::OPEN, closure, Driving::PressureGradient(0.3), 1e-3);
        flow.threads = threads;
        let mut rng = saltus::rng::SplitMix64::new(8);
        for x in flow.vel.u.iter_mut().chain(flow.vel.v.iter_mut()) {
            *x = rng.uniform(-1.0, 1.0);
        }
        for _ in 0..5 {
            flow.step(1e-3);
        }
        (flow.vel, flow.pressure)
    };
    let one = run(1);
    for threads in [2, 3, 5] {
        assert!(run(threads) == one, "{threads} threads differ from one");
    }
}

#[test]
fn courant_number_one_stays_stable_on_a_perturbed_turbulent_field() {
    // The largest Courant number a case may ask for: 300 steps of a tripped channel at
    // Re_tau = 180 with WALE, whose energy must stay bounded by the driving.
    let (h, ut, nu) = (1.0, 1.0, 1.0 / 180.0);
    let grid = Grid::channel([16, 16, 24], [2.0 * PI, PI, 2.0 * h], 1.5);
    let walls = Walls::CLOSED;
    let closure = Closure::Wale { constant: saltus::les::closures::WALE_CONSTANT };
    let mut flow = ChannelFlow::new(grid.clone(), walls, closure, Driving::PressureGradient(ut * ut / h), nu);
    let mean = |z: f64| ut * saltus::les::initial::reichardt_u_plus(walls.wall_distance(z, 2.0 * h) * ut / nu);
    flow.vel = saltus::les::initial::perturbed(&grid, &walls, &mean, 15.0, 0.2, 100.0 * nu / ut, 3);
    flow.make_solenoidal();
    let e0 = flow.vel.u.iter().map(|u| u * u).sum::<f64>();
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let dt = flow.stable_dt(1.0);
        flow.step(dt);
        assert!(flow.largest_courant(dt).0.is_finite(), "non-finite at t = {}", flow.time);
        worst = worst.max(flow.vel.u.iter().map(|u| u * u).sum::<f64>() / e0);
    }
    println!("cfl = 1: 300 steps to t = {:.3} h/u*, max energy ratio {worst:.3}", flow.time);
    assert!(worst < 1.5, "energy grew by {worst}");
}
