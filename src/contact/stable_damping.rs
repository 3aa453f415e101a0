//! Keeping the explicit dashpots stable when a grain's contacts are heavily damped.
//!
//! The contact forces are explicit: the dashpots of eqs. 26–27 act on the relative velocities at
//! the start of the step. A grain whose dashpots sum to a rate `Gamma / m` above about `2 / dt`
//! overshoots: its relative velocity reverses and grows each step until the Coulomb limit caps
//! the tangential force, and the grain then chatters at that cap (a spin of
//! `mu F_n dt R / I`, about 100 rad/s for a 0.5 mm grain under three layers at a 1 us step) and
//! can break out of a packing. Dry contacts never come near (beta of e = 0.95 is -0.016), but
//! a contact made slowly in water is film-damped far past critical (beta about -3.6 at the wet
//! table's edge), and a buried grain has four to six of them; through its small moment of
//! inertia (`I = 0.4 m R^2`) the tangential dashpots reach the limit first.
//!
//! Each contact's dashpots are therefore scaled by `min(1, 0.8 / max(r_i, r_j))`, with `r` the
//! grain's summed dashpot rate times the step ([`dashpot_rate`]), taken from the step before (a
//! contact's damping grows smoothly from zero overlap, so the lag is harmless). The scale is
//! the same for both grains of a contact, which still pushes them equally and oppositely
//! (momentum is kept to round-off). A grain's scaled rates then sum to at most 0.8 per step, so
//! the eigenvalues of the damping's update matrix (real, by symmetry under the mass weighting)
//! lie in `[0, 1.6]` by Gershgorin's theorem, counting each contact once for the grain and once
//! for its partner: the update cannot grow (that takes an eigenvalue above 2), whatever the
//! damping. Where the step resolves the dashpots (`r <= 0.8`: dry contacts, e.g. 0.62 at most in
//! `cases/bed_pour.toml` with e = 0.5, and film-damped ones at small steps) nothing changes;
//! where it does not (2.6 for the median loose grain of a settled bed in water at a 1 us step),
//! the contact loses the damping that the step cannot carry, and a film-damped contact (whose
//! rebound is nearly nil anyway) stops a little less abruptly.

use super::lanes::Lane;

/// Rate `gamma_n / m + gamma_t (1/m + a^2 / I)` [1/s] at which one contact's normal and
/// tangential dashpots `gamma_n`, `gamma_t` [kg/s] damp a grain of translational inertia `m`
/// [kg] (added mass included) and moment of inertia `I` [kg m^2], touching at lever arm `a` [m]:
/// the largest eigenvalue of the contact's damping matrix for that grain, bounded by the sum.
pub fn dashpot_rate(gamma_n: f64, gamma_t: f64, mass: f64, moment: f64, arm: f64) -> f64 {
    gamma_n / mass + gamma_t * (1.0 / mass + arm * arm / moment)
}

/// Largest summed dashpot rate times the step that a grain keeps [-].
pub const RESOLVED_DASHPOT_RATE: f64 = 0.8;

/// Factor `min(1, 0.8 / max(r_i, r_j))` on the dashpots of a contact between grains whose
/// summed dashpot rates times the step are `r_i`, `r_j` (zero for a fixed grain or a wall).
pub fn dashpot_scale(rate_step_i: f64, rate_step_j: f64) -> f64 {
    let r = rate_step_i.max(rate_step_j);
    if r <= RESOLVED_DASHPOT_RATE { 1.0 } else { RESOLVED_DASHPOT_RATE / r }
}

/// [`dashpot_scale`] of a batch of contacts side by side (see [`crate::contact::lanes`]).
#[inline(always)]
pub fn dashpot_scale_lanes<T: Lane>(rate_step_i: T, rate_step_j: T) -> T {
    let r = rate_step_i.max(rate_step_j);
    let resolved = T::splat(RESOLVED_DASHPOT_RATE);
    let resolved_here = r.le(resolved);
    // Most contacts are resolved: no division unless one of the batch is not.
    if T::all(resolved_here) {
        return T::splat(1.0);
    }
    T::select(resolved_here, T::splat(1.0), resolved / r)
}

/// Summed dashpot rate times the step [-] of one contact at the deepest point of a head-on
/// impact at `speed` [m/s]: what [`dashpot_scale`] holds to 0.8. A solid sphere of radius
/// `radius` [m] and mass `mass` [kg] (the grain's own, added mass included), a pair of effective
/// modulus `youngs`, shear modulus `shear` [Pa], radius `pair_radius` [m] and mass `pair_mass`
/// [kg] (the sphere's own against a rigid wall), damping ratio `beta` of eq. 30, tangential
/// dashpot only `with_friction`; `dt` [s]. The dashpots grow as `overlap^{1/4}`, so the deepest
/// point, at the Hertz overlap, is where the rate peaks; it grows only as `speed^{1/10}`.
#[allow(clippy::too_many_arguments)]
pub fn impact_rate_step(
    beta: f64,
    youngs: f64,
    shear: f64,
    pair_radius: f64,
    pair_mass: f64,
    radius: f64,
    mass: f64,
    with_friction: bool,
    speed: f64,
    dt: f64,
) -> f64 {
    let overlap = super::hertz_impact(pair_mass, pair_radius, youngs, speed).max_overlap;
    let root = (pair_radius * overlap).sqrt();
    let prefactor = super::law::DAMPING_PREFACTOR * beta.abs();
    let gamma_n = prefactor * (2.0 * youngs * root * pair_mass).sqrt();
    let gamma_t = if with_friction { prefactor * (8.0 * shear * root * pair_mass).sqrt() } else { 0.0 };
    dt * dashpot_rate(gamma_n, gamma_t, mass, 0.4 * mass * radius * radius, radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashpot_scales_side_by_side_are_each_the_scale_alone() {
        use crate::contact::lanes::F64x4;
        // Batches mixed, all resolved and none resolved; a NaN rate (a blown-up grain) too.
        let batches = [
            ([0.0, 0.3, 0.8, 0.8000001], [2.6, 40.0, 0.79, 1e-300]),
            ([0.1, 0.2, 0.5, 0.8], [0.79, 0.0, 1e-300, 0.3]),
            ([3.0, 5.0, 0.1, f64::NAN], [0.2, 0.2, 9.0, 1.5]),
            ([f64::NAN, 0.1, 0.0, 0.7], [0.5, f64::NAN, 0.0, 0.8]),
        ];
        for (i, j) in batches {
            let (i, j) = (F64x4(i), F64x4(j));
            let four = dashpot_scale_lanes(i, j);
            for l in 0..4 {
                assert_eq!(four.0[l].to_bits(), dashpot_scale(i.0[l], j.0[l]).to_bits());
            }
        }
    }

    #[test]
    fn impact_rate_of_a_strongly_damped_wall_impact_is_the_laws_dashpots_over_the_mass() {
        // 0.5 mm quartz (softened E = 1e8) on a rigid wall at 0.5 m/s, e = 0.01 (beta -0.827):
        // the normal dashpot alone, from eq. 26 at the Hertz overlap, and with the tangential
        // one through the sphere's 3.5/m.
        let mat = super::super::ElasticMaterial { youngs_modulus: 1e8, poisson_ratio: 0.17 };
        let (e, g) = (super::super::effective_youngs(&mat, None), super::super::effective_shear(&mat, None));
        let (r, m, dt) = (2.5e-4, 2650.0 * 4.0 / 3.0 * std::f64::consts::PI * 2.5e-4f64.powi(3), 1.3678e-6);
        let beta = 0.01f64.ln() / (0.01f64.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
        let d = super::super::hertz_impact(m, r, e, 0.5).max_overlap;
        let gamma_n = -1.825_741_858_350_553_7 * beta * (2.0 * e * (r * d).sqrt() * m).sqrt();
        let normal = impact_rate_step(beta, e, g, r, m, r, m, false, 0.5, dt);
        assert!((normal / (gamma_n / m * dt) - 1.0).abs() < 1e-12, "{normal}");
        let both = impact_rate_step(beta, e, g, r, m, r, m, true, 0.5, dt);
        let gamma_t = -1.825_741_858_350_553_7 * beta * (8.0 * g * (r * d).sqrt() * m).sqrt();
        assert!((both - normal - 3.5 * gamma_t / m * dt).abs() < 1e-12 * both, "{both}");
        assert!(both > RESOLVED_DASHPOT_RATE, "this impact is past what 0.2 T_R resolves: {both}");
    }

    /// Explicit steps of `m v' = -gamma v` for a grain with `n` identical contacts to walls,
    /// their dashpots scaled or not; returns |v| after `steps` from v = 1.
    fn damp(rate_step: f64, contacts: usize, scaled: bool, steps: usize) -> f64 {
        let total = rate_step * contacts as f64;
        let s = if scaled { dashpot_scale(total, 0.0) } else { 1.0 };
        let mut v = 1.0f64;
        for _ in 0..steps {
            v -= total * s * v;
        }
        v.abs()
    }

    #[test]
    fn scaled_dashpots_decay_at_any_damping_where_explicit_ones_grow() {
        for &(r, n) in &[(0.5, 5), (1.0, 4), (10.0, 6), (1e4, 3)] {
            let unscaled = damp(r, n, false, 50);
            let scaled = damp(r, n, true, 50);
            assert!(unscaled > 1e3, "rate {r} x {n}: unscaled |v| = {unscaled} should have grown");
            // A fifth of the velocity left each step, never reversed.
            assert!((scaled - 0.2f64.powi(50)).abs() < 1e-40, "rate {r} x {n}: scaled |v| = {scaled}");
        }
    }

    #[test]
    fn resolved_dashpots_are_left_alone_and_unresolved_ones_are_cut_to_the_resolved_rate() {
        for r in [0.0, 1e-4, 0.5, 0.8] {
            assert_eq!(dashpot_scale(r, 0.5 * r), 1.0);
            assert_eq!(dashpot_scale(0.0, r), 1.0);
        }
        for r in [0.81, 2.0, 1e6] {
            assert!((dashpot_scale(r, 0.3) * r - 0.8).abs() < 1e-15);
            assert!((dashpot_scale(0.3, r) * r - 0.8).abs() < 1e-15);
        }
    }

    #[test]
    fn a_grain_pair_chain_keeps_its_damped_update_bounded() {
        // A row of grains joined by equal dashpots, each pushing its two grains equally and
        // oppositely: the update matrix is I - s r L with L the chain's Laplacian, whose
        // eigenvalues reach 4, so unscaled steps grow for r > 1/2; scaled ones never do, and
        // the alternating start loses energy at every step.
        let (n, r) = (12, 5.0);
        let rate = |k: usize| if k == 0 || k == n - 1 { r } else { 2.0 * r };
        let mut v: Vec<f64> = (0..n).map(|k| if k % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let energy0: f64 = v.iter().map(|x| x * x).sum();
        for _ in 0..200 {
            let mut dv = vec![0.0; n];
            for k in 0..n - 1 {
                let s = dashpot_scale(rate(k), rate(k + 1));
                let f = -r * s * (v[k] - v[k + 1]);
                dv[k] += f;
                dv[k + 1] -= f;
            }
            let momentum_before: f64 = v.iter().sum();
            let energy_before: f64 = v.iter().map(|x| x * x).sum();
            for k in 0..n {
                v[k] += dv[k];
            }
            let momentum_after: f64 = v.iter().sum();
            let energy_after: f64 = v.iter().map(|x| x * x).sum();
            assert!((momentum_after - momentum_before).abs() < 1e-12);
            assert!(energy_after <= energy_before, "energy rose from {energy_before} to {energy_after}");
        }
        let energy: f64 = v.iter().map(|x| x * x).sum();
        assert!(energy < 1e-3 * energy0, "energy {energy} from {energy0}");
    }

    #[test]
    fn tangential_dashpots_damp_a_sphere_three_and_a_half_times_faster_than_its_translation() {
        // Solid sphere, contact at its surface: 1/m + R^2/(0.4 m R^2) = 3.5/m.
        let (m, r) = (2.0, 0.5);
        let rate = dashpot_rate(0.0, 1.0, m, 0.4 * m * r * r, r);
        assert!((rate - 3.5 / m).abs() < 1e-15);
    }
}
