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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::material::effective_youngs;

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
