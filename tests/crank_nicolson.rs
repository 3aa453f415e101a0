//! The Crank–Nicolson drag update through the whole schedule: bounded at extreme steps,
//! second order for alpha = 1/2 and first order for alpha = 1, against an independent RK4
//! solution of the same equation of motion.

mod common;
use common::*;
use saltus::case::Case;
use saltus::derived::{stokes_response_time, terminal_velocity};
use saltus::forces::added_mass::added_mass;
use saltus::forces::drag::DragLaw;
use saltus::math::sphere_volume;

const D: f64 = 5e-4;
const RHO_P: f64 = 2650.0;
const RHO_F: f64 = 998.2;
const G: f64 = 9.81;

fn nu() -> f64 {
    1.0016e-3 / RHO_F
}

fn tau_p() -> f64 {
    stokes_response_time(D, RHO_P, RHO_F, nu())
}

fn case_with(dt: f64, end: f64, alpha: f64) -> Case {
    let mut c = settling_case();
    c.time.step = dt;
    c.time.end = end;
    c.time.output_interval = end;
    c.integrator.crank_nicolson_alpha = alpha;
    c.validate().expect("valid");
    c
}

/// u_z(t) from rest by classical RK4 with 20 000 steps: (m + m_a) du/dt = -V (rho_p - rho_f) g + beta(|u|) (-u).
fn reference_velocity(t_end: f64) -> f64 {
    let m = RHO_P * sphere_volume(D) + added_mass(0.5, RHO_F, D);
    let weight = sphere_volume(D) * (RHO_P - RHO_F) * G;
    let f = |u: f64| (-weight - DragLaw::SchillerNaumann.beta(u.abs(), D, RHO_F, nu()) * u) / m;
    let n = 20_000;
    let h = t_end / n as f64;
    let mut u = 0.0;
    for _ in 0..n {
        let k1 = f(u);
        let k2 = f(u + 0.5 * h * k1);
        let k3 = f(u + 0.5 * h * k2);
        let k4 = f(u + h * k3);
        u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    u
}

fn observed_order(alpha: f64) -> f64 {
    let t_end = tau_p();
    let reference = reference_velocity(t_end);
    let errors: Vec<f64> = [10u32, 20, 40, 80]
        .iter()
        .map(|&n| {
            let h = vertical_velocity_history(&case_with(t_end / n as f64, t_end, alpha));
            let (t, u) = *h.last().unwrap();
            assert!((t - t_end).abs() < 1e-12);
            (u - reference).abs()
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
    println!(
        "alpha {alpha}: |u - u_RK4| at t = tau_p for dt = tau_p/10, /20, /40, /80: {shown:?}, orders {orders:.3?}"
    );
    orders[orders.len() - 1]
}

#[test]
fn crank_nicolson_half_converges_at_second_order() {
    let p = observed_order(0.5);
    assert!((p - 2.0).abs() < 0.1, "order {p}");
}

#[test]
fn backward_euler_alpha_one_converges_at_first_order() {
    let p = observed_order(1.0);
    assert!((p - 1.0).abs() < 0.1, "order {p}");
}

fn assert_bounded_and_terminal(dt: f64, end: f64) {
    let w_t = terminal_velocity(DragLaw::SchillerNaumann, D, RHO_P, RHO_F, nu(), G);
    let h = vertical_velocity_history(&case_with(dt, end, 0.5));
    let peak = h.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let last = h.last().unwrap().1;
    println!("dt/tau_p = {:.0e}: peak |u| {peak:.6e}, final {last:.6e}, w_t {w_t:.6e}", dt / tau_p());
    // Bounded: never faster than 1.5 w_t. Terminal: the plateau is the exact fixed point.
    assert!(peak < 1.5 * w_t, "peak {peak}");
    assert!((-last / w_t - 1.0).abs() < 1e-6, "final {last} vs {w_t}");
}

#[test]
fn crank_nicolson_stays_bounded_and_reaches_terminal_at_dt_ten_tau_p() {
    assert_bounded_and_terminal(10.0 * tau_p(), 400.0 * tau_p());
}

#[test]
fn crank_nicolson_stays_bounded_and_reaches_terminal_at_dt_one_thousandth_tau_p() {
    assert_bounded_and_terminal(1e-3 * tau_p(), 12.0 * tau_p());
}

#[test]
fn crank_nicolson_is_bounded_and_moves_at_terminal_velocity_for_dt_over_tau_p_from_1e_minus_3_to_1e3() {
    // Crank–Nicolson is A-stable but not L-stable: at dt >> tau_p the velocity may alternate
    // about w_t (never beyond 2 w_t), while the theta-averaged velocity that moves the grain settles
    // on w_t. Displacement over the second half of the run / time must equal w_t to 1 %.
    let w_t = terminal_velocity(DragLaw::SchillerNaumann, D, RHO_P, RHO_F, nu(), G);
    for k in -3..=3 {
        let dt = 10f64.powi(k) * tau_p();
        let steps = ((40.0 / 10f64.powi(k)).ceil() as usize).max(2000); // at least 40 tau_p
        let case = case_with(dt, dt * steps as f64, 0.5);
        let mut sim = saltus::systems::run::Simulation::new(&case, None).unwrap();
        let mut peak: f64 = 0.0;
        let mut z_half = 0.0;
        for n in 1..=steps {
            assert!(sim.step_once().is_none());
            let p = sim.particles()[0];
            assert!(p.velocity.iter().chain(p.position.iter()).all(|c| c.is_finite()));
            peak = peak.max(p.velocity.norm());
            if n == steps / 2 {
                z_half = p.position.z;
            }
        }
        let z_end = sim.particles()[0].position.z;
        let mean = (z_half - z_end) / (dt * (steps / 2) as f64);
        println!("dt/tau_p = 1e{k}: peak |u|/w_t = {:.4}, mean settling speed / w_t = {:.6}", peak / w_t, mean / w_t);
        assert!(peak <= 2.0 * w_t * (1.0 + 1e-9), "dt/tau_p 1e{k}: peak {peak}");
        assert!((mean / w_t - 1.0).abs() < 0.01, "dt/tau_p 1e{k}: mean {mean}");
    }
}
