//! Chung & Ooi (2011) impact benchmarks 1–8 (anchors section 1) through the whole schedule:
//! Rapier detects, the Hertz–Mindlin system acts.

mod common;
use common::*;
use saltus::contact::{ElasticMaterial, effective_youngs, hertz_impact};
use std::f64::consts::PI;

const GLASS: (f64, f64, f64) = (48e9, 0.20, 2800.0);
const LIMESTONE: (f64, f64, f64) = (20e9, 0.25, 2500.0);
const AL_ALLOY: (f64, f64, f64) = (70e9, 0.30, 2699.0);
const MG_ALLOY: (f64, f64, f64) = (40e9, 0.35, 1800.0);
const AL_OXIDE: (f64, f64, f64) = (380e9, 0.23, 4000.0);
const CAST_IRON: (f64, f64, f64) = (100e9, 0.25, 7000.0);
const AL_ALLOY_4: (f64, f64, f64) = (70e9, 0.33, 2700.0);
const STEEL: (f64, f64, f64) = (208e9, 0.30, 7850.0);
const POLYETHYLENE: (f64, f64, f64) = (1e9, 0.40, 1400.0);
const NYLON: (f64, f64, f64) = (2.5e9, 0.40, 1000.0);
const COPPER: (f64, f64, f64) = (120e9, 0.35, 8900.0);

fn mass(rho: f64, r: f64) -> f64 {
    rho * 4.0 / 3.0 * PI * r.powi(3)
}

fn elastic(m: (f64, f64, f64)) -> ElasticMaterial {
    ElasticMaterial { youngs_modulus: m.0, poisson_ratio: m.1 }
}

/// Max overlap, max normal force and duration of the logged contact.
fn measure(log: &[saltus::systems::contacts::ContactRecord], dt: f64) -> (f64, f64, f64) {
    let d = log.iter().map(|c| c.overlap).fold(0.0, f64::max);
    let f = log.iter().map(|c| c.normal_force).fold(0.0, f64::max);
    (d, f, log.len() as f64 * dt)
}

fn within(got: f64, want: f64, tol: f64) -> bool {
    (got / want - 1.0).abs() < tol
}

#[test]
fn test_1_head_on_equal_spheres_match_hertz_within_1_percent() {
    let r = 0.01;
    println!("test 1: two spheres R = 10 mm, +-10 m/s, e = 1");
    println!(
        "{:<10} {:>12} {:>12} {:>12}   (Chung & Ooi: glass 274.1 um 10.697 kN 40.34 us; limestone 368.3 um 7.108 kN 54.20 us)",
        "material", "delta_max", "F_max", "t_c"
    );
    for (name, m, published) in
        [("glass", GLASS, (274.1e-6, 10.697e3, 40.34e-6)), ("limestone", LIMESTONE, (368.3e-6, 7.108e3, 54.20e-6))]
    {
        let h = hertz_impact(mass(m.2, r) / 2.0, r / 2.0, effective_youngs(&elastic(m), Some(&elastic(m))), 20.0);
        let dt = h.duration / 2000.0;
        let grains = [
            ([-r - 1e-5, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0; 3], r, false),
            ([r + 1e-5, 0.0, 0.0], [-10.0, 0.0, 0.0], [0.0; 3], r, false),
        ];
        let imp = Impact {
            material: m,
            grains: &grains,
            floor: false,
            restitution: 1.0,
            friction: 0.35,
            attractive: false,
            dt,
            end: 1.3 * h.duration,
        };
        let (_, log) = imp.run();
        let (d, f, t) = measure(&log, dt);
        println!("{name:<10} {:>9.2} um {:>9.3} kN {:>9.2} us", d * 1e6, f * 1e-3, t * 1e6);
        for (got, want, what) in [(d, published.0, "delta_max"), (f, published.1, "F_max"), (t, published.2, "t_c")] {
            assert!(within(got, want, 0.01), "{name} {what}: {got} vs {want}");
        }
    }
}

#[test]
fn test_2_sphere_on_rigid_plane_matches_hertz_within_1_percent() {
    let r = 0.1;
    println!("test 2: sphere R = 0.1 m onto a rigid plane at 0.2 m/s, e = 1");
    for (name, m, published) in
        [("Al alloy", AL_ALLOY, (49.72e-6, 11.370e3, 731.6e-6)), ("Mg alloy", MG_ALLOY, (52.12e-6, 7.233e3, 767.0e-6))]
    {
        let h = hertz_impact(mass(m.2, r), r, effective_youngs(&elastic(m), None), 0.2);
        let dt = h.duration / 2000.0;
        let grains = [([0.0, 0.0, r + 1e-6], [0.0, 0.0, -0.2], [0.0; 3], r, false)];
        let imp = Impact {
            material: m,
            grains: &grains,
            floor: true,
            restitution: 1.0,
            friction: 0.0,
            attractive: false,
            dt,
            end: 1.2 * h.duration,
        };
        let (_, log) = imp.run();
        let (d, f, t) = measure(&log, dt);
        println!(
            "{name:<10} delta_max {:>7.2} um (published {:.2}), F_max {:>7.3} kN ({:.3}), t_c {:>7.1} us ({:.1})",
            d * 1e6,
            published.0 * 1e6,
            f * 1e-3,
            published.1 * 1e-3,
            t * 1e6,
            published.2 * 1e6
        );
        for (got, want, what) in [(d, published.0, "delta_max"), (f, published.1, "F_max"), (t, published.2, "t_c")] {
            assert!(within(got, want, 0.01), "{name} {what}: {got} vs {want}");
        }
    }
}

/// Resolution of the restitution runs. Contact starts and ends inside a step, so the restitution
/// error falls only like dt/t_c: 6e-5 at t_H/4000, 1.3e-5 at t_H/16000 (e = 0.2, attractive).
const STEPS_PER_CONTACT: f64 = 40_000.0;

/// Outgoing over incoming normal speed of a sphere dropped on the plane at 3.9 m/s.
fn restitution(m: (f64, f64, f64), e: f64, attractive: bool) -> (f64, f64) {
    let r = 2.5e-3;
    let h = hertz_impact(mass(m.2, r), r, effective_youngs(&elastic(m), None), 3.9);
    let dt = h.duration / STEPS_PER_CONTACT;
    let grains = [([0.0, 0.0, r + 1e-7], [0.0, 0.0, -3.9], [0.0; 3], r, false)];
    // Heavy damping stretches the contact (up to 2 t_H at e = 0.01): run long enough to separate.
    let span = if e < 0.1 {
        2.8
    } else if e < 0.3 {
        1.45
    } else {
        1.2
    };
    let imp = Impact {
        material: m,
        grains: &grains,
        floor: true,
        restitution: e,
        friction: 0.0,
        attractive,
        dt,
        end: span * h.duration,
    };
    let (mut sim, log) = imp.run();
    (sim.particles()[0].velocity.z / 3.9, log.len() as f64 * dt / h.duration)
}

#[test]
fn test_3_restitution_out_versus_in_in_both_normal_force_modes() {
    // Attractive mode: out = in to 1e-5. Clipped (F_n >= 0): anchors 0.2 -> 0.325, 0.5 -> 0.550,
    // 0.8 -> 0.808, 0.95 -> 0.9505.
    let clipped_anchor = [(0.2, 0.325), (0.5, 0.550), (0.8, 0.808), (0.95, 0.9505)];
    let (_, t1) = restitution(AL_OXIDE, 1.0, false);
    println!("test 3: sphere R = 2.5 mm onto a plane at 3.9 m/s (elastic t_c/t_Hertz = {t1:.4})");
    println!(
        "{:<10} {:>6} {:>12} {:>10} {:>12} {:>10}",
        "material", "e in", "attractive", "t_c/t_H", "clipped", "t_c/t_H"
    );
    for (name, m) in [("Al oxide", AL_OXIDE), ("cast iron", CAST_IRON)] {
        for e in [0.01, 0.2, 0.5, 0.8, 0.95, 1.0] {
            let (ea, ta) = restitution(m, e, true);
            let (ec, tc) = restitution(m, e, false);
            println!("{name:<10} {e:>6} {ea:>12.6} {ta:>10.4} {ec:>12.6} {tc:>10.4}");
            // To 1e-5 from e = 0.2 up; at e = 0.01 the contact lasts 2.6 t_H and the result is
            // within 0.5 % of the input.
            let tol = if e < 0.1 { 5e-3 * e } else { 1e-5 };
            assert!((ea - e).abs() < tol, "{name} attractive e {e}: {ea}");
            if let Some((_, want)) = clipped_anchor.iter().find(|(i, _)| *i == e) {
                assert!((ec - want).abs() < 1.5e-3, "{name} clipped e {e}: {ec} vs {want}");
            }
            assert!(ec >= ea - 1e-9, "clipping never lowers the restitution");
            // Damping lengthens the contact (anchors: t_c/t_H = 1.296, 1.093, 1.0053).
            if let Some((_, want)) = [(0.2, 1.296), (0.5, 1.093), (0.95, 1.0053)].iter().find(|(i, _)| *i == e) {
                assert!((ta - want).abs() < 1.5e-3, "{name} e {e}: t_c/t_H {ta} vs {want}");
            }
        }
    }
}

#[test]
fn test_4_oblique_impact_gross_sliding_branch_within_1_percent() {
    let (r, v, e, mu) = (2.5e-3, 3.9, 0.98, 0.092);
    println!("test 4: oblique impact, |v| = 3.9 m/s, e = 0.98, mu = 0.092");
    println!(
        "{:<9} {:>5} {:>9} {:>9} {:>11} {:>11} {:>8} {:>8}",
        "material", "theta", "e_t", "theory", "omega'", "theory", "phi'", "theory"
    );
    for (name, m) in [("Al oxide", AL_OXIDE), ("Al alloy", AL_ALLOY_4)] {
        let h = hertz_impact(mass(m.2, r), r, effective_youngs(&elastic(m), None), v);
        let dt = h.duration / 2000.0;
        for deg in [5.0f64, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 85.0] {
            let th = deg.to_radians();
            let (vt, vn) = (v * th.sin(), v * th.cos());
            let grains = [([0.0, 0.0, r + 1e-7], [vt, 0.0, -vn], [0.0; 3], r, false)];
            let imp = Impact {
                material: m,
                grains: &grains,
                floor: true,
                restitution: e,
                friction: mu,
                attractive: false,
                dt,
                end: 1.5 * h.duration,
            };
            let (mut sim, _) = imp.run();
            let p = sim.particles()[0];
            let e_t = p.velocity.x / vt;
            let omega = p.spin.y;
            // Rebound angle of the contact point's velocity.
            let phi = ((p.velocity.x - r * omega) / p.velocity.z).atan().to_degrees();
            // The theory takes the normal restitution the contact actually gives (input 0.98 ->
            // 0.9802 with the force clipped at zero).
            let e = p.velocity.z / vn;
            let sliding = th.tan() > 3.5 * mu * (1.0 + e);
            let (et_th, om_th, phi_th) = (
                1.0 - mu * (1.0 + e) / th.tan(),
                2.5 * mu * (1.0 + e) * vn / r,
                ((th.tan() - 3.5 * mu * (1.0 + e)) / e).atan().to_degrees(),
            );
            println!(
                "{name:<9} {deg:>5} {e_t:>9.4} {:>9} {omega:>11.1} {:>11} {phi:>8.2} {:>8}",
                if sliding { format!("{et_th:.4}") } else { "-".into() },
                if sliding { format!("{om_th:.1}") } else { "-".into() },
                if sliding { format!("{phi_th:.2}") } else { "-".into() }
            );
            if sliding {
                assert!(
                    within(e_t, et_th, 0.01) && within(omega, om_th, 0.01) && within(phi, phi_th, 0.01),
                    "{name} {deg}: e_t {e_t} omega {omega} phi {phi}"
                );
            }
        }
    }
}

#[test]
fn test_5_tangential_impact_sliding_branch_spin_is_minus_five() {
    // R omega'/(mu Vn) = -2.5 (1 + e) = -5 for Psi = Vt/(mu Vn) > 3.5 (1 + e) = 7 (our spin is
    // positive for forward rolling: compare its magnitude).
    let (r, vn, mu) = (10e-6, 5.0, 0.3);
    println!("test 5: R = 10 um, Vn = 5 m/s, e = 1, mu = 0.3");
    for (name, m) in [("steel", STEEL), ("polyethylene", POLYETHYLENE)] {
        let h = hertz_impact(mass(m.2, r), r, effective_youngs(&elastic(m), None), vn);
        let dt = h.duration / 2000.0;
        for psi in [1.0, 4.0, 8.0, 10.0, 14.0, 20.0] {
            let vt = psi * mu * vn;
            let grains = [([0.0, 0.0, r + 1e-9], [vt, 0.0, -vn], [0.0; 3], r, false)];
            let imp = Impact {
                material: m,
                grains: &grains,
                floor: true,
                restitution: 1.0,
                friction: mu,
                attractive: true,
                dt,
                end: 1.5 * h.duration,
            };
            let (mut sim, log) = imp.run();
            let s = r * sim.particles()[0].spin.y / (mu * vn);
            // Rigid-body theory levers the friction at R; the law levers it at R - delta/2 (anchors
            // section 1), which for the soft polyethylene (delta_max/R = 2.7 %) lowers the spin by
            // 1.1 %. The theory is compared with the impulse-weighted lever arm.
            let (num, den) = log.iter().fold((0.0, 0.0), |(a, b), c| {
                let ft = c.force_on_i.x.abs();
                (a + ft * (r - 0.5 * c.overlap), b + ft)
            });
            let arm = num / den / r;
            println!(
                "{name:<13} Psi {psi:>5}: R omega'/(mu Vn) = {:.4} (rigid-body theory -5, with lever arm {arm:.4} R: {:.4})",
                -s,
                -5.0 * arm
            );
            // Just above Psi = 7 the contact still sticks briefly at its end (the Mindlin spring's
            // compliance, larger for nu = 0.4): the branch is asserted from Psi = 10.
            if psi >= 10.0 {
                assert!(within(s, 5.0 * arm, 0.01) && within(s, 5.0, 0.012), "{name} Psi {psi}: {s}");
            }
        }
    }
}

/// (beta, chi) for a sphere spinning at omega0 about y, dropped at 0.2 m/s onto a plane (test 6)
/// or onto a fixed sphere of radius `target` (test 8): beta = -(slip after)/(slip before),
/// chi = 3.5 mu (1 + e) Vn/(R omega0) with the normal restitution e the contact gives (input 0.5,
/// 0.55 with the normal force clipped at zero).
fn spin_impact(m: (f64, f64, f64), omega0: f64, target: Option<f64>) -> (f64, f64) {
    let (r, vn, e, mu) = (0.1, 0.2, 0.5, 0.4);
    let h = hertz_impact(mass(m.2, r), r, effective_youngs(&elastic(m), None), vn);
    let dt = h.duration / 2000.0;
    let grains_plane = [([0.0, 0.0, r + 1e-7], [0.0, 0.0, -vn], [0.0, omega0, 0.0], r, false)];
    let grains_sphere = target.map(|big| {
        [
            ([0.0, 0.0, big + r + 1e-7], [0.0, 0.0, -vn], [0.0, omega0, 0.0], r, false),
            ([0.0, 0.0, 0.0], [0.0; 3], [0.0; 3], big, true),
        ]
    });
    let grains: &[_] = match &grains_sphere {
        Some(g) => g,
        None => &grains_plane,
    };
    let imp = Impact {
        material: m,
        grains,
        floor: target.is_none(),
        restitution: e,
        friction: mu,
        attractive: false,
        dt,
        end: 1.5 * h.duration,
    };
    let (mut sim, _) = imp.run();
    let p = sim.particles()[0];
    // Contact point at the bottom: slip = v_x - R omega_y.
    let before = -r * omega0;
    let after = p.velocity.x - r * p.spin.y;
    let e_n = p.velocity.z / vn;
    (-after / before, 3.5 * mu * (1.0 + e_n) * vn / (r * omega0))
}

#[test]
fn test_6_spinning_sphere_on_plane_sliding_branch() {
    // chi = 3.5 mu (1+e) Vn/(R omega0); sliding branch chi < 1: beta = chi - 1.
    println!("test 6: R = 0.1 m, Vn = 0.2 m/s, e = 0.5, mu = 0.4");
    for (name, m) in [("Al alloy", AL_ALLOY), ("nylon", NYLON)] {
        for omega0 in [0.175, 2.0, 4.0, 6.0, 10.0, 21.0] {
            let (beta, chi) = spin_impact(m, omega0, None);
            println!("{name:<9} omega0 {omega0:>6}: chi {chi:.4} beta {beta:.4} (sliding theory {:.4})", chi - 1.0);
            if chi < 0.9 {
                assert!((beta - (chi - 1.0)).abs() < 0.01 * (1.0 - chi), "{name} omega0 {omega0}: {beta}");
            }
        }
    }
}

#[test]
fn test_7_mirrored_spins_give_no_relative_slip() {
    // Two equal spheres at +-0.2 m/s, spins mirrored so their contact points move together.
    let (r, w) = (0.1, 5.0);
    for (name, m) in [("Al alloy", AL_ALLOY), ("copper", COPPER)] {
        let h = hertz_impact(mass(m.2, r) / 2.0, r / 2.0, effective_youngs(&elastic(m), Some(&elastic(m))), 0.4);
        let dt = h.duration / 2000.0;
        let grains = [
            ([-r - 1e-7, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, w, 0.0], r, false),
            ([r + 1e-7, 0.0, 0.0], [-0.2, 0.0, 0.0], [0.0, -w, 0.0], r, false),
        ];
        let imp = Impact {
            material: m,
            grains: &grains,
            floor: false,
            restitution: 0.5,
            friction: 0.4,
            attractive: true,
            dt,
            end: 1.5 * h.duration,
        };
        let (mut sim, log) = imp.run();
        assert!(!log.is_empty());
        let p = sim.particles();
        println!(
            "test 7 {name}: spins {:.6} {:.6}, tangential velocities {:.2e} {:.2e}",
            p[0].spin.y, p[1].spin.y, p[0].velocity.z, p[1].velocity.z
        );
        for (q, w0) in [(p[0], w), (p[1], -w)] {
            assert!((q.spin.y - w0).abs() < 1e-9 * w && q.velocity.z.abs() < 1e-12 && q.velocity.y.abs() < 1e-12);
        }
    }
}

#[test]
fn test_8_sphere_onto_fixed_large_sphere_sliding_branch() {
    println!("test 8: R = 0.1 m onto a fixed sphere R = 0.5 m, Vn = 0.2 m/s, e = 0.5, mu = 0.4");
    for (name, m) in [("Al alloy", AL_ALLOY), ("nylon", NYLON)] {
        for omega0 in [6.0, 10.0, 21.0] {
            let (beta, chi) = spin_impact(m, omega0, Some(0.5));
            println!("{name:<9} omega0 {omega0:>5}: chi {chi:.4} beta {beta:.4} (theory {:.4})", chi - 1.0);
            assert!((beta - (chi - 1.0)).abs() < 0.01 * (1.0 - chi), "{name} omega0 {omega0}: {beta}");
        }
    }
}
