//! Threshold of motion and the flume relations saltation is compared with (anchors section 6).
//! Every relation takes and returns dimensionless numbers.

/// Shields number `theta = u*^2 / (R g D)`, with `R = rho_p/rho_f - 1`; u* [m/s], g [m/s^2],
/// D [m].
pub fn shields_number(friction_velocity: f64, submerged_specific_gravity: f64, g: f64, diameter: f64) -> f64 {
    friction_velocity * friction_velocity / (submerged_specific_gravity * g * diameter)
}

/// Dimensionless grain size `D* = D (R g / nu^2)^(1/3)`; D [m], g [m/s^2], nu [m^2/s].
pub fn dimensionless_grain_size(diameter: f64, submerged_specific_gravity: f64, g: f64, nu: f64) -> f64 {
    diameter * (submerged_specific_gravity * g / (nu * nu)).cbrt()
}

/// Critical Shields number of Soulsby & Whitehouse (1997, Proc. Coastal Dynamics '97, 149–158):
/// `theta_c = 0.30/(1 + 1.2 D*) + 0.055 (1 - exp(-0.020 D*))`.
pub fn soulsby_whitehouse_threshold(d_star: f64) -> f64 {
    0.30 / (1.0 + 1.2 * d_star) + 0.055 * (1.0 - (-0.020 * d_star).exp())
}

/// The critical Shields number Sklar & Dietrich (2004, Water Resour. Res. 40, W06301) normalised
/// their compilation of saltation data with, for every source alike.
pub const SKLAR_DIETRICH_THRESHOLD: f64 = 0.03;

/// Transport stage `T* = theta/theta_c - 1`.
pub fn transport_stage(theta: f64, theta_c: f64) -> f64 {
    theta / theta_c - 1.0
}

/// Sklar & Dietrich (2004) fits to flume saltation data against the transport stage T* (with
/// theta_c = 0.03): hop height `Hs/D = 1.44 T*^0.50`, length `Ls/D = 8.0 T*^0.88`, and mean
/// particle velocity `Up/sqrt(R g D) = 1.56 T*^0.56`. The data scatter by about a factor 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SklarDietrich {
    pub height: f64,
    pub length: f64,
    pub velocity: f64,
}

impl SklarDietrich {
    pub fn at(stage: f64) -> SklarDietrich {
        let t = stage.max(0.0);
        SklarDietrich { height: 1.44 * t.powf(0.50), length: 8.0 * t.powf(0.88), velocity: 1.56 * t.powf(0.56) }
    }
}

/// Meyer-Peter & Müller (1948) bedload relation `q* = 8 (theta - 0.047)^1.5`, zero below the
/// threshold.
pub fn meyer_peter_muller(theta: f64) -> f64 {
    8.0 * (theta - 0.047).max(0.0).powf(1.5)
}

/// Wong & Parker (2006, J. Hydraul. Eng. 132:1159) re-analysis of the same data:
/// `q* = 3.97 (theta - 0.0495)^1.5`, zero below the threshold.
pub fn wong_parker(theta: f64) -> f64 {
    3.97 * (theta - 0.0495).max(0.0).powf(1.5)
}

/// Pähtz & Durán (2020, Phys. Rev. Lett. 124:168001) transport rate from granular physics,
/// `q* = 2 sqrt(theta_t) / (kappa mu_b) (theta - theta_t) [1 + c_M / mu_b (theta - theta_t)]`
/// with kappa = 0.4, the bed friction coefficient mu_b = 0.63 and c_M = 1.7, zero below the
/// threshold `theta_t`: linear in the excess near the threshold (the transported grains'
/// energy dissipated by drag and lasting contacts), quadratic far above it (collisions). Its
/// constants come from grain-scale simulations, not from a fit to flume rates; its authors set
/// it against bedload in water and saltation in air. Its `theta_t` is the threshold below
/// which transport stops; the report takes the Soulsby–Whitehouse threshold of the run's
/// grains for it, as for the other relations.
pub fn pahtz_duran(theta: f64, theta_t: f64) -> f64 {
    let (kappa, mu_b, c_m) = (0.4, 0.63, 1.7);
    let excess = (theta - theta_t).max(0.0);
    2.0 * theta_t.max(0.0).sqrt() / (kappa * mu_b) * excess * (1.0 + c_m / mu_b * excess)
}

/// Einstein number `q* = q_s / sqrt(R g D^3)`; q_s [m^2/s] (grain volume per unit width and time).
pub fn einstein_number(q_s: f64, submerged_specific_gravity: f64, g: f64, diameter: f64) -> f64 {
    q_s / (submerged_specific_gravity * g * diameter.powi(3)).sqrt()
}

/// Mean streamwise velocity of the moving grains [m/s] at friction velocity `u_star` [m/s] over a
/// bed whose threshold friction velocity is `u_star_c` [m/s]: `4.4 (u* - u*_c)`, zero below the
/// threshold (Lajeunesse, Malverti & Charru 2010, J. Geophys. Res. 115, F04001: 1.15–5.5 mm
/// grains over mobile beds in water, filmed from above, every grain above a velocity threshold
/// counted, rolling and saltating alike).
pub fn lajeunesse_velocity(u_star: f64, u_star_c: f64) -> f64 {
    LAJEUNESSE_SLOPE * (u_star - u_star_c).max(0.0)
}

/// The slope `a` of Lajeunesse, Malverti & Charru's `u_s = a (u* - u*_c)`.
pub const LAJEUNESSE_SLOPE: f64 = 4.4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_millimetre_quartz_threshold_matches_anchors() {
        // Anchors section 6: D* = 12.63, theta_c = 0.0308, u*_c = 1.58 cm/s.
        let (r, nu) = (2650.0 / 998.2 - 1.0, 1.0016e-3 / 998.2);
        let d_star = dimensionless_grain_size(5e-4, r, 9.81, nu);
        assert!((d_star - 12.63).abs() < 0.01, "D* {d_star}");
        let theta_c = soulsby_whitehouse_threshold(d_star);
        assert!((theta_c - 0.0308).abs() < 5e-5, "theta_c {theta_c}");
        let u_c = (theta_c * r * 9.81 * 5e-4).sqrt();
        assert!((u_c - 0.0158).abs() < 5e-5, "u*_c {u_c}");
        assert!((shields_number(u_c, r, 9.81, 5e-4) - theta_c).abs() < 1e-15);
    }

    #[test]
    fn flume_relations_take_their_published_values_and_vanish_below_threshold() {
        let f = SklarDietrich::at(1.0);
        assert_eq!((f.height, f.length, f.velocity), (1.44, 8.0, 1.56));
        let f4 = SklarDietrich::at(4.0);
        assert!((f4.height - 2.88).abs() < 1e-12 && (f4.length / (8.0 * 4f64.powf(0.88)) - 1.0).abs() < 1e-15);
        assert_eq!(SklarDietrich::at(-0.5).length, 0.0);
        assert!((meyer_peter_muller(0.147) - 8.0 * 0.1f64.powf(1.5)).abs() < 1e-15);
        assert_eq!((meyer_peter_muller(0.04), wong_parker(0.049)), (0.0, 0.0));
        assert!((wong_parker(0.1495) - 3.97e-1 * 0.1f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn pahtz_duran_rate_is_linear_near_its_threshold_and_quadratic_far_above() {
        assert_eq!(pahtz_duran(0.02, 0.03), 0.0);
        // By hand at theta_t = 0.0308 (0.5 mm quartz) and T* = 2: 2 sqrt(0.0308) / 0.252
        // x 0.0616 x (1 + 1.7 x 0.0616 / 0.63) = 0.100061.
        assert!((pahtz_duran(3.0 * 0.0308, 0.0308) - 0.100061).abs() < 1e-6, "{}", pahtz_duran(0.0924, 0.0308));
        // Near the threshold the slope is 2 sqrt(theta_t) / (kappa mu_b).
        let slope = pahtz_duran(0.0308 + 1e-9, 0.0308) / 1e-9;
        assert!((slope / (2.0 * 0.0308f64.sqrt() / 0.252) - 1.0).abs() < 1e-6, "{slope}");
        // Far above it the quadratic term: q* / excess^2 -> 2 sqrt(theta_t) c_M / (kappa mu_b^2).
        let far = pahtz_duran(1e4, 0.0308) / (1e4f64 - 0.0308).powi(2);
        assert!((far / (2.0 * 0.0308f64.sqrt() * 1.7 / (0.4 * 0.63 * 0.63)) - 1.0).abs() < 1e-4, "{far}");
    }

    #[test]
    fn lajeunesse_velocity_is_linear_in_the_excess_friction_velocity() {
        assert_eq!(lajeunesse_velocity(0.01, 0.02), 0.0);
        assert!((lajeunesse_velocity(0.03, 0.02) - 0.044).abs() < 1e-15);
    }
}
