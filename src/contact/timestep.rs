//! Time scales of contact: what bounds the DEM step.

use super::material::ElasticMaterial;
use std::f64::consts::PI;

/// Rayleigh time `T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)` [s], `G = E/(2(1 + nu))`, for a
/// sphere of radius `radius` [m] and density `density` [kg/m^3] (anchors section 1; the step is
/// usually kept to 10–20 % of it).
pub fn rayleigh_time(radius: f64, density: f64, m: &ElasticMaterial) -> f64 {
    PI * radius * (density / m.shear_modulus()).sqrt() / (0.1631 * m.poisson_ratio + 0.8766)
}

/// Elastic Hertz impact at closing speed `v0` [m/s] with effective mass `m_star` [kg], radius
/// `r_star` [m] and modulus `e_star` [Pa]: maximum overlap [m], maximum force [N] and contact
/// duration [s] (anchors section 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzImpact {
    pub max_overlap: f64,
    pub max_force: f64,
    pub duration: f64,
}

pub fn hertz_impact(m_star: f64, r_star: f64, e_star: f64, v0: f64) -> HertzImpact {
    let max_overlap = (15.0 * m_star * v0 * v0 / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let max_force = 4.0 / 3.0 * e_star * r_star.sqrt() * max_overlap.powf(1.5);
    let duration = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v0)).powf(0.2);
    HertzImpact { max_overlap, max_force, duration }
}

/// Steps per Hertz contact time below which a collision is under-resolved: at ten steps the
/// integrator still tracks the peak overlap to a few per cent.
pub const STEPS_PER_CONTACT: f64 = 10.0;

/// The likely cause of a contact whose overlap went beyond `max_ratio` of the smaller radius
/// `r_min` [m], for the run's message: the DEM step `dt` [s] against the Hertz contact time
/// at the pair's closing speed `v` [m/s] (effective mass `m_star` [kg], radius `r_star` [m],
/// modulus `e_star` [Pa]); else the elastic impact's own overlap at that speed; else grains
/// placed overlapping or pressed harder than the stiffness holds.
pub fn deep_overlap_cause(
    dt: f64,
    m_star: f64,
    r_star: f64,
    e_star: f64,
    v: f64,
    r_min: f64,
    max_ratio: f64,
) -> String {
    if v > 0.0 && v.is_finite() {
        let h = hertz_impact(m_star, r_star, e_star, v);
        let resolved = h.duration / STEPS_PER_CONTACT;
        if dt > resolved {
            return format!(
                "the DEM step {dt:.3e} s is {:.1}x the {:.3e} s that resolves a Hertz contact at this closing speed {v:.3e} m/s (contact time {:.3e} s / {STEPS_PER_CONTACT}, E* = {e_star:.3e} Pa): lower time.step or raise time.dem_substeps",
                dt / resolved,
                resolved,
                h.duration
            );
        }
        if h.max_overlap > max_ratio * r_min {
            return format!(
                "an elastic impact at {v:.3e} m/s overlaps {:.0} % of the radius at E* = {e_star:.3e} Pa: the contacts are too soft for these speeds (raise contacts.youngs_modulus or lower the driving)",
                100.0 * h.max_overlap / r_min
            );
        }
    }
    format!(
        "grains placed overlapping, or pressed together harder than E* = {e_star:.3e} Pa holds (check the initial positions and the forces; lower time.step or raise time.dem_substeps)"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::material::effective_youngs;

    #[test]
    fn deep_overlap_cause_names_the_step_the_softness_or_the_placement() {
        // Glass R = 10 mm at 20 m/s: contact time 40.34 us, peak overlap 274 um = 2.7 % of R.
        let glass = ElasticMaterial { youngs_modulus: 48e9, poisson_ratio: 0.2 };
        let e_star = effective_youngs(&glass, Some(&glass));
        let m = 2800.0 * 4.0 / 3.0 * PI * 1e-6;
        let too_long = deep_overlap_cause(8.068e-6, m / 2.0, 5e-3, e_star, 20.0, 1e-2, 0.01);
        assert!(too_long.contains("is 2.0x") && too_long.contains("time.step"), "{too_long}");
        let soft = deep_overlap_cause(1e-6, m / 2.0, 5e-3, e_star, 20.0, 1e-2, 0.01);
        assert!(soft.contains("overlaps 3 %") && soft.contains("youngs_modulus"), "{soft}");
        let placed = deep_overlap_cause(1e-6, m / 2.0, 5e-3, e_star, 20.0, 1e-2, 0.05);
        assert!(placed.starts_with("grains placed overlapping"), "{placed}");
        assert!(deep_overlap_cause(1e-6, m, 5e-3, e_star, 0.0, 1e-2, 0.05).starts_with("grains placed"));
    }

    #[test]
    fn chung_ooi_test_1_closed_forms_match_the_published_values() {
        // Glass spheres R = 10 mm, +-10 m/s: 274.1 um, 10.697 kN, 40.34 us (anchors section 1).
        let glass = ElasticMaterial { youngs_modulus: 48e9, poisson_ratio: 0.2 };
        let m = 2800.0 * 4.0 / 3.0 * PI * 1e-6;
        let h = hertz_impact(m / 2.0, 5e-3, effective_youngs(&glass, Some(&glass)), 20.0);
        assert!((h.max_overlap / 274.1e-6 - 1.0).abs() < 1e-3, "{}", h.max_overlap);
        assert!((h.max_force / 10.697e3 - 1.0).abs() < 1e-3, "{}", h.max_force);
        assert!((h.duration / 40.34e-6 - 1.0).abs() < 1e-3, "{}", h.duration);
    }

    #[test]
    fn softening_lengthens_rayleigh_time_as_e_to_the_minus_one_half() {
        let a = ElasticMaterial { youngs_modulus: 7e10, poisson_ratio: 0.17 };
        let b = ElasticMaterial { youngs_modulus: 7e8, poisson_ratio: 0.17 };
        let r = rayleigh_time(2.5e-4, 2650.0, &b) / rayleigh_time(2.5e-4, 2650.0, &a);
        assert!((r - 10.0).abs() < 1e-12);
    }
}
