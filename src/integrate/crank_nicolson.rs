//! Crank–Nicolson treatment of drag, supplement eqs. 31–34 (after the scheme used in the
//! supplement's LES–DEM model), for
//!
//! `m du/dt = beta(|U_f - u|) (U_f - u) + F_explicit`,
//!
//! with `m` the particle's inertia (its mass plus any added mass) and every force but drag
//! explicit.
//!
//! Read critically, the supplement's scheme is: a theta-step with the drag rate frozen at the old
//! slip (eqs. 32–33, `K' = dt beta / m`), the theta-averaged slip `Delta U` (eq. 34), then a final
//! update `u'' = u + (1/2) K' Delta U` (eq. 31). Since eq. 33 is exactly `u' = u + K' Delta U`, the
//! factor 1/2 halves the drag rate: the scheme relaxes with time constant `2 tau` whatever the step,
//! so it is inconsistent (see the unit tests). With factor 1 the final update is the theta-step
//! itself; freezing `beta` at the old slip then makes it first order in time for any
//! `alpha_CN`, because `beta` varies with the slip. We keep eq. 33's form and re-evaluate `beta`
//! at the averaged slip of eq. 34 (one predictor–corrector pass), which restores second order for
//! `alpha_CN = 1/2` and keeps the unconditional stability of the implicit linear part for
//! `alpha_CN >= 1/2`.

use crate::math::Vec3;

/// Smallest `alpha_CN` for which the theta-step is unconditionally stable.
pub const ALPHA_STABLE_MIN: f64 = 0.5;

/// One theta-step (supplement eq. 33) of `du/dt = (U_f - u)/tau + a`:
/// `u' = (u + K [U_f - (1 - alpha) u] + dt a) / (1 + alpha K)`, with `K = dt/tau` the drag
/// rate times the step (eq. 32), `a` the explicit acceleration [m/s^2], velocities in m/s.
pub fn theta_step(u: Vec3, fluid_velocity: Vec3, accel: Vec3, k: f64, dt: f64, alpha: f64) -> Vec3 {
    (u + (fluid_velocity - u * (1.0 - alpha)) * k + accel * dt) / (1.0 + alpha * k)
}

/// The supplement's eqs. 31–34 as printed, for pure drag relaxation toward `U_f`, with the factor
/// on the final update (eq. 31 prints 1/2) as a parameter. Kept to show why the project uses
/// factor 1: see the module docs.
pub fn supplement_update(u: Vec3, fluid_velocity: Vec3, k: f64, alpha: f64, final_factor: f64) -> Vec3 {
    let predicted = theta_step(u, fluid_velocity, Vec3::zeros(), k, 0.0, alpha); // eq. 33
    let averaged_slip = fluid_velocity - (u * (1.0 - alpha) + predicted * alpha); // eq. 34
    u + averaged_slip * (final_factor * k) // eq. 31
}

/// Result of one particle velocity update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragUpdate {
    /// New velocity [m/s].
    pub velocity: Vec3,
    /// Linear drag coefficient [kg/s] the final pass used: the drag over the step is
    /// `beta (U_f - u_avg)` with `u_avg = (1 - alpha) u_old + alpha u_new`.
    pub beta: f64,
}

/// Crank–Nicolson velocity update with drag implicit (see module docs): a theta-step with
/// `beta` at the old slip, then the same step with `beta` at the theta-averaged slip.
/// `inertia` [kg], `dt` [s], `explicit_force` [N], `beta_of_slip` maps a slip speed [m/s] to a
/// linear drag coefficient [kg/s].
pub fn crank_nicolson_drag_step(
    u: Vec3,
    fluid_velocity: Vec3,
    explicit_force: Vec3,
    inertia: f64,
    dt: f64,
    alpha: f64,
    beta_of_slip: impl Fn(f64) -> f64,
) -> DragUpdate {
    let accel = explicit_force / inertia;
    let beta0 = beta_of_slip((fluid_velocity - u).norm());
    let predicted = theta_step(u, fluid_velocity, accel, dt * beta0 / inertia, dt, alpha);
    let averaged = u * (1.0 - alpha) + predicted * alpha;
    let beta = beta_of_slip((fluid_velocity - averaged).norm());
    let velocity = theta_step(u, fluid_velocity, accel, dt * beta / inertia, dt, alpha);
    DragUpdate { velocity, beta }
}

/// Position update consistent with the theta-step: `x + dt [(1 - alpha) u_old + alpha u_new]`
/// (trapezoidal for `alpha = 1/2`). Positions in m, velocities in m/s, `dt` in s.
pub fn theta_position(x: Vec3, u_old: Vec3, u_new: Vec3, dt: f64, alpha: f64) -> Vec3 {
    x + (u_old * (1.0 - alpha) + u_new * alpha) * dt
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Error at t = T of the linear relaxation u' = (1 - u)/tau from u = 0, tau = 1.
    fn relaxation_error(step: impl Fn(Vec3, f64) -> Vec3, n: usize, t_end: f64) -> f64 {
        let dt = t_end / n as f64;
        let mut u = Vec3::zeros();
        for _ in 0..n {
            u = step(u, dt);
        }
        (u.x - (1.0 - (-t_end).exp())).abs()
    }

    #[test]
    fn supplement_factor_one_half_is_inconsistent_and_factor_one_converges_second_order() {
        let uf = Vec3::new(1.0, 0.0, 0.0);
        let half = |n| relaxation_error(|u, dt| supplement_update(u, uf, dt, 0.5, 0.5), n, 1.0);
        let one = |n| relaxation_error(|u, dt| supplement_update(u, uf, dt, 0.5, 1.0), n, 1.0);
        // Factor 1/2 relaxes as exp(-t/(2 tau)): the error tends to exp(-1/2) - exp(-1) = 0.2387.
        let limit = (-0.5f64).exp() - (-1.0f64).exp();
        assert!((half(10_000) - limit).abs() < 1e-4, "factor 1/2 error {}", half(10_000));
        assert!((half(100) - half(1000)).abs() < 1e-3, "factor 1/2 error does not shrink with dt");
        // Factor 1: the trapezoidal rule, error ratio 4 per halving of dt.
        let order = (one(100) / one(200)).log2();
        assert!((order - 2.0).abs() < 0.01, "order {order}");
    }

    #[test]
    fn theta_step_is_bounded_and_exact_at_steady_state_for_huge_steps() {
        // Amplification (1 - (1-alpha) K)/(1 + alpha K) has modulus < 1 for alpha >= 1/2.
        let uf = Vec3::new(0.0, 0.0, -0.2);
        for &alpha in &[0.5, 0.75, 1.0] {
            for &k in &[1e-3, 1.0, 10.0, 1e3, 1e8] {
                let mut u = Vec3::new(3.0, 0.0, 0.0);
                let mut prev = (u - uf).norm();
                for _ in 0..200 {
                    u = theta_step(u, uf, Vec3::zeros(), k, 1.0, alpha);
                    let slip = (u - uf).norm();
                    assert!(slip <= prev * (1.0 + 1e-12), "alpha {alpha} K {k} grew");
                    prev = slip;
                }
                let fixed = theta_step(uf, uf, Vec3::zeros(), k, 1.0, alpha);
                assert!((fixed - uf).norm() <= 4.0 * f64::EPSILON * uf.norm(), "steady state moved");
            }
        }
    }
}
