//! Shear and spin lift of Loth & Dorgan (2009, Environ. Fluid Mech. 9:187), supplement eqs. 8–15,
//! with the corrections of anchors section 4:
//!
//! - `J` is used normalised (`J* = J/J(inf)`, `J(inf) = 2.255`), so the shear part tends to
//!   Saffman's (1965) lift `1.615 mu D^2 |w| sqrt(|omega|/nu)` for large `epsilon`;
//! - with `omega = curl U` and `w = U_f - u_p` the shear part points along `w x omega` and the spin
//!   part along `w x Omega_p` (the supplement prints the opposite order, which would push a lagging
//!   particle toward slower fluid);
//! - the equilibrium-spin factors of eq. 15 are clipped at zero beyond their fitted range
//!   (`Re_omega > 133`, `Re_p > 171`), where they would reverse the lift.
//!
//! The force is written in forms that stay finite as `|w| -> 0` or `|omega| -> 0`, where it
//! tends to zero.

use crate::math::Vec3;
use serde::Deserialize;
use std::f64::consts::PI;

/// How the spin part of the lift is sized.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SpinLift {
    /// The supplement's model: magnitude from the equilibrium spin `Omega*_eq` (eq. 15), the
    /// tracked spin only inside `C_L,Omega` (eq. 14) and for the direction.
    #[default]
    Equilibrium,
    /// Magnitude and direction from the tracked spin, `Omega*_p = |Omega_p| D/|w|` (Rubinow &
    /// Keller 1961 behaviour: a spinning sphere lifts in still fluid).
    Tracked,
}

/// Normalised lift function `J*(epsilon)` (supplement eq. 10 divided by `J(inf) = 2.255`;
/// McLaughlin 1991 for small `epsilon`, Mei 1992 fit in between, large-`epsilon` asymptote).
pub fn lift_j_star(eps: f64) -> f64 {
    if eps <= 0.0 {
        0.0
    } else if eps < 0.1 {
        // ln(1/eps^2) written as -2 ln(eps): finite where 1/eps^2 would overflow.
        14.176 * PI * PI * eps.powi(5) * 2.0 * eps.ln()
    } else if eps <= 20.0 {
        0.3 * (1.0 + (2.5 * (eps.log10() + 0.191)).tanh()) * (2.0 / 3.0 + (6.0 * (eps - 0.32)).tanh())
    } else {
        1.0 - 0.287 / (eps * eps)
    }
}

/// `(12.92/pi) J*(epsilon)`: the shear-lift coefficient per unit `epsilon` (eq. 9, first term,
/// over `epsilon`). Finite for every `epsilon >= 0`, infinity included (`J* -> 1`), so the force
/// can be formed as `|w| sqrt(|omega| nu)` times it without the `|w|^2 epsilon` product that is
/// 0/0 at zero slip.
pub fn shear_lift_per_epsilon(eps: f64) -> f64 {
    12.92 / PI * lift_j_star(eps)
}

/// Shear-lift coefficient `C_L,shear = (12.92/pi) epsilon J*(epsilon)`, `epsilon =
/// sqrt(omega*/Re_p)` (eq. 9, first term).
pub fn shear_lift_coefficient(re_p: f64, omega_star: f64) -> f64 {
    let eps = (omega_star / re_p).sqrt();
    eps * shear_lift_per_epsilon(eps)
}

/// Spin-lift coefficient `C_L,Omega` (eq. 14, Loth & Dorgan after Rubinow & Keller 1961).
pub fn spin_lift_coefficient(re_p: f64, spin_star: f64) -> f64 {
    1.0 - (0.675 + 0.15 * (1.0 + (0.28 * (spin_star - 2.0)).tanh())) * (0.18 * re_p.sqrt()).tanh()
}

/// The Reynolds-number factors of eq. 15, `(1 - 0.0075 Re_omega)(1 - 0.062 Re_p^1/2 - 0.001 Re_p)`,
/// each clipped at zero beyond its fitted range, where it would reverse the lift.
pub fn equilibrium_spin_factors(re_p: f64, re_omega: f64) -> f64 {
    (1.0 - 0.0075 * re_omega).max(0.0) * (1.0 - 0.062 * re_p.sqrt() - 0.001 * re_p).max(0.0)
}

/// Equilibrium spin `Omega*_eq = (omega*/2)(1 - 0.0075 Re_omega)(1 - 0.062 Re_p^1/2 - 0.001 Re_p)`
/// (eq. 15), each factor clipped at zero.
pub fn equilibrium_spin(re_p: f64, omega_star: f64, re_omega: f64) -> f64 {
    0.5 * omega_star * equilibrium_spin_factors(re_p, re_omega)
}

/// Total lift coefficient of a sphere spinning at its equilibrium rate (eq. 9 with
/// `Omega*_p = Omega*_eq`), as a function of `Re_p` and `omega*` (`Re_omega = omega* Re_p`).
pub fn equilibrium_lift_coefficient(re_p: f64, omega_star: f64) -> f64 {
    let spin = equilibrium_spin(re_p, omega_star, omega_star * re_p);
    shear_lift_coefficient(re_p, omega_star) + spin * spin_lift_coefficient(re_p, spin)
}

/// The dimensionless rates of eq. 13: `omega* = |omega| D/|w|` and `Omega*_p = |Omega_p| D/|w|`,
/// from the slip `|w|` [m/s], vorticity and spin magnitudes [1/s] and diameter [m]. Infinite at
/// zero slip; they enter the force only through functions that saturate there.
pub fn rotation_numbers(slip: f64, vorticity: f64, spin: f64, diameter: f64) -> (f64, f64) {
    (vorticity * diameter / slip, spin * diameter / slip)
}

fn unit_or_zero(v: Vec3) -> Vec3 {
    let n = v.norm();
    if n > 0.0 && n.is_finite() { v / n } else { Vec3::zeros() }
}

/// Lift force [N] (supplement eq. 8 with the corrections above) on a sphere of `diameter` [m]
/// with slip `w = U_f - u_p` [m/s], fluid vorticity [1/s] and particle spin [rad/s], in fluid of
/// density `rho` [kg/m^3] and kinematic viscosity `nu` [m^2/s].
///
/// Eq. 8 is `(pi/8) rho D^2 |w|^2 C_L` along the lift directions; each part of `|w|^2 C_L` is
/// formed so that it stays finite as `|w| -> 0` (eqs. 9, 13 and 15 combined):
/// `|w|^2 C_L,shear = |w| sqrt(|omega| nu) (12.92/pi) J*(epsilon)` with `epsilon =
/// sqrt(omega*/Re_p) = sqrt(|omega| nu)/|w|`; `|w|^2 Omega*_eq = |w| |omega| D / 2` times the
/// factors of eq. 15; `|w|^2 Omega*_p = |w| |Omega_p| D`.
pub fn loth_dorgan_lift(
    w: Vec3,
    vorticity: Vec3,
    spin: Vec3,
    diameter: f64,
    rho: f64,
    nu: f64,
    mode: SpinLift,
) -> Vec3 {
    let slip = w.norm();
    if slip == 0.0 {
        return Vec3::zeros();
    }
    let (vort, spin_mag, d) = (vorticity.norm(), spin.norm(), diameter);
    let re_p = slip * d / nu;
    let prefactor = PI / 8.0 * rho * d * d;
    let eps = (vort * nu).sqrt() / slip;
    let shear = prefactor * slip * (vort * nu).sqrt() * shear_lift_per_epsilon(eps);
    let mut f = unit_or_zero(w.cross(&vorticity)) * shear;
    let spin_dir = unit_or_zero(w.cross(&spin));
    if spin_dir != Vec3::zeros() {
        let (_, spin_star) = rotation_numbers(slip, vort, spin_mag, d);
        let c_omega = spin_lift_coefficient(re_p, spin_star);
        let slip_sq_times_spin = match mode {
            SpinLift::Equilibrium => 0.5 * slip * vort * d * equilibrium_spin_factors(re_p, vort * d * d / nu),
            SpinLift::Tracked => slip * spin_mag * d,
        };
        f += spin_dir * (prefactor * slip_sq_times_spin * c_omega);
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: f64 = 998.2;
    const NU: f64 = 1.0034e-6;

    #[test]
    fn lift_coefficients_match_anchor_values() {
        // Anchors section 4, computed from the formulas.
        let c1 = equilibrium_lift_coefficient(1.0, 1.0);
        let c10 = equilibrium_lift_coefficient(10.0, 1.0);
        println!("C_L(1, 1) = {c1:.4}, C_L(10, 1) = {c10:.4}");
        assert!((c1 - 3.370).abs() < 5e-4, "{c1}");
        assert!((c10 - 0.312).abs() < 5e-4, "{c10}");
    }

    #[test]
    fn shear_lift_tends_to_saffman_at_large_epsilon() {
        // Saffman (1965): F = 1.615 mu D^2 |w| sqrt(|omega|/nu), J* -> 1.
        let (d, slip) = (1e-4, 1e-4);
        let vort = 100.0f64.powi(2) * slip * slip / NU; // epsilon = 100
        let f = loth_dorgan_lift(
            Vec3::new(slip, 0.0, 0.0),
            Vec3::new(0.0, 0.0, -vort),
            Vec3::zeros(),
            d,
            RHO,
            NU,
            SpinLift::Equilibrium,
        );
        let saffman = 1.615 * RHO * NU * d * d * slip * (vort / NU).sqrt();
        assert!((f.norm() / saffman - 1.0).abs() < 1e-3, "{} vs {saffman}", f.norm());
    }

    #[test]
    fn lagging_particle_in_shear_is_pushed_toward_faster_fluid() {
        // U = (S y, 0, 0): omega = curl U = (0, 0, -S). A particle slower than the fluid (w along +x),
        // spinning at its equilibrium rate omega/2, is lifted toward +y by both parts.
        let s = 50.0;
        let omega = Vec3::new(0.0, 0.0, -s);
        let w = Vec3::new(0.01, 0.0, 0.0);
        let shear_only = loth_dorgan_lift(w, omega, Vec3::zeros(), 5e-4, RHO, NU, SpinLift::Equilibrium);
        let with_spin = loth_dorgan_lift(w, omega, omega * 0.5, 5e-4, RHO, NU, SpinLift::Equilibrium);
        assert!(shear_only.y > 0.0 && shear_only.x == 0.0 && shear_only.z == 0.0);
        assert!(with_spin.y > shear_only.y);
        // A particle leading the flow goes the other way.
        assert!(loth_dorgan_lift(-w, omega, Vec3::zeros(), 5e-4, RHO, NU, SpinLift::Equilibrium).y < 0.0);
    }

    #[test]
    fn back_spinning_sphere_in_still_fluid_lifts() {
        // Moving along +x with its top surface moving backward: spin along -y. Lift along +z.
        let u_p = Vec3::new(0.1, 0.0, 0.0);
        let spin = Vec3::new(0.0, -200.0, 0.0);
        let f = loth_dorgan_lift(-u_p, Vec3::zeros(), spin, 5e-4, RHO, NU, SpinLift::Tracked);
        assert!(f.z > 0.0 && f.x.abs() < 1e-20 && f.y.abs() < 1e-20, "{f:?}");
        // The seed's model sizes spin lift by the fluid vorticity: none in still fluid.
        assert_eq!(loth_dorgan_lift(-u_p, Vec3::zeros(), spin, 5e-4, RHO, NU, SpinLift::Equilibrium), Vec3::zeros());
    }

    #[test]
    fn lift_vanishes_without_slip_or_vorticity_and_is_never_nan() {
        let omega = Vec3::new(0.0, 0.0, -10.0);
        assert_eq!(loth_dorgan_lift(Vec3::zeros(), omega, omega, 5e-4, RHO, NU, SpinLift::Tracked), Vec3::zeros());
        assert_eq!(
            loth_dorgan_lift(
                Vec3::new(0.1, 0.0, 0.0),
                Vec3::zeros(),
                Vec3::zeros(),
                5e-4,
                RHO,
                NU,
                SpinLift::Equilibrium
            ),
            Vec3::zeros()
        );
        // Approaching zero slip the force shrinks like |w|.
        let f1 =
            loth_dorgan_lift(Vec3::new(1e-9, 0.0, 0.0), omega, Vec3::zeros(), 5e-4, RHO, NU, SpinLift::Equilibrium)
                .norm();
        let f2 =
            loth_dorgan_lift(Vec3::new(1e-10, 0.0, 0.0), omega, Vec3::zeros(), 5e-4, RHO, NU, SpinLift::Equilibrium)
                .norm();
        assert!(f1.is_finite() && (f1 / f2 - 10.0).abs() < 1e-3, "{f1} {f2}");
        // Approaching zero vorticity: epsilon -> 0, shear lift -> 0 continuously.
        for &v in &[1e-3, 1e-9, 1e-15, 1e-300] {
            let f = loth_dorgan_lift(
                Vec3::new(0.1, 0.0, 0.0),
                Vec3::new(0.0, 0.0, -v),
                Vec3::zeros(),
                5e-4,
                RHO,
                NU,
                SpinLift::Equilibrium,
            );
            assert!(f.norm().is_finite() && f.norm() < 1e-9, "vorticity {v}: {f:?}");
        }
    }

    #[test]
    fn the_force_is_eq_8_with_the_named_coefficients() {
        // Away from zero slip, the finite forms equal (pi/8) rho D^2 |w|^2 C_L built from
        // eqs. 9, 13, 14, 15 as the named functions state them.
        let (d, w, omega) = (5e-4, Vec3::new(0.02, 0.0, 0.003), Vec3::new(0.0, -40.0, 5.0));
        let spin = Vec3::new(1.0, -150.0, 2.0);
        let slip = w.norm();
        let re_p = slip * d / NU;
        let (omega_star, spin_star) = rotation_numbers(slip, omega.norm(), spin.norm(), d);
        let q = PI / 8.0 * RHO * d * d * slip * slip;
        let shear = unit_or_zero(w.cross(&omega)) * q * shear_lift_coefficient(re_p, omega_star);
        let dir = unit_or_zero(w.cross(&spin));
        let eq = equilibrium_spin(re_p, omega_star, omega.norm() * d * d / NU);
        let c_omega = spin_lift_coefficient(re_p, spin_star);
        for (mode, spin_number) in [(SpinLift::Equilibrium, eq), (SpinLift::Tracked, spin_star)] {
            let want = shear + dir * q * spin_number * c_omega;
            let got = loth_dorgan_lift(w, omega, spin, d, RHO, NU, mode);
            assert!((got - want).norm() <= 1e-13 * want.norm(), "{mode:?}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn lift_is_finite_down_to_the_smallest_slips() {
        // Subnormal slips: epsilon and the rotation numbers overflow to infinity, the force does
        // not (it tends to zero like |w|).
        let omega = Vec3::new(0.0, 0.0, -1.0e4);
        for &s in &[1e-150, 1e-300, 1e-310, f64::MIN_POSITIVE * 1e-10] {
            for mode in [SpinLift::Equilibrium, SpinLift::Tracked] {
                let f = loth_dorgan_lift(Vec3::new(s, 0.0, 0.0), omega, omega * 0.5, 5e-4, RHO, NU, mode);
                assert!(f.iter().all(|c| c.is_finite()) && f.norm() < 1e-100, "slip {s:e} {mode:?}: {f:?}");
            }
        }
    }

    #[test]
    fn j_star_branch_points_are_finite_with_stated_jumps() {
        // At epsilon = 0.1 McLaughlin's asymptote gives -6.45e-3 and Mei's fit -2.06e-3: a jump of
        // 4.4e-3, small against J*(inf) = 1. At epsilon = 20 both give 0.9993 to within 2e-4.
        let below = lift_j_star(0.1 * (1.0 - 1e-12));
        let above = lift_j_star(0.1);
        assert!((below + 6.45e-3).abs() < 1e-4 && (above + 2.06e-3).abs() < 1e-4, "{below} {above}");
        let (a, b) = (lift_j_star(20.0), lift_j_star(20.0 * (1.0 + 1e-12)));
        assert!((a - b).abs() < 2e-4 && (b - 0.99928).abs() < 1e-5, "{a} {b}");
        for &e in &[1e-300, 1e-10, 0.05, 0.1, 1.0, 20.0, 1e3, 1e300] {
            assert!(lift_j_star(e).is_finite());
        }
        assert!(lift_j_star(1e6) > 0.999_999 && lift_j_star(1e6) < 1.0);
    }

    #[test]
    fn lift_stays_finite_and_bounded_by_saffman_from_re_1e_8_to_1e4() {
        // Lagging particle at equilibrium spin. Where epsilon < 0.1 (fast slip, weak shear)
        // McLaughlin's J* is slightly negative: the shear lift reverses, as he found; elsewhere
        // the lift points to the faster fluid. The shear part never exceeds Saffman's value.
        let d = 5e-4;
        let omega = Vec3::new(0.0, 0.0, -20.0);
        for k in -8..=4 {
            let slip = 10f64.powi(k) * NU / d;
            let w = Vec3::new(slip, 0.0, 0.0);
            let f = loth_dorgan_lift(w, omega, omega * 0.5, d, RHO, NU, SpinLift::Equilibrium);
            let shear = loth_dorgan_lift(w, omega, Vec3::zeros(), d, RHO, NU, SpinLift::Equilibrium);
            let eps = (20.0 * NU).sqrt() / slip;
            let saffman = 1.615 * RHO * NU * d * d * slip * (20.0 / NU).sqrt();
            assert!(f.iter().all(|c| c.is_finite()), "Re_p 1e{k}: {f:?}");
            assert!(shear.norm() <= saffman * (1.0 + 1e-12), "Re_p 1e{k}");
            if eps > 0.25 {
                assert!(f.y > 0.0, "Re_p 1e{k}: {f:?}");
            }
        }
    }
}
