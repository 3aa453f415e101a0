//! Prandtl's mixing length over a bed of grains, for a flow that resolves no eddies (a column
//! averaged over the bed's area): `nu_t = l^2 |S|`, `|S| = sqrt(2 S_ij S_ij)`, the length
//! growing upward with the water's share of each level,
//!
//! `l(z) = kappa ∫_0^z max(phi_b - phi(s), 0) / phi_b ds`
//!
//! (Li & Sawamoto 1995, J. Hydraul. Eng. 121(5):409; the length of the coupled bedload models of
//! Maurin, Chauchat, Chareyre & Frey 2015, Phys. Fluids 27:113302), `phi` the plane-averaged
//! solid fraction of every grain, resting or moving, and `phi_b` the packing of the bed at rest.
//! Inside the bed no eddy mixes; in clear water `l = kappa (z - d)`, `d` the height where the
//! integral starts to grow: the bed sets its own zero plane, and it moves with the bed as grains
//! leave and land. The one constant is von Kármán's; the packing is the bed's, measured.
//!
//! Optionally the length is damped near the bed as near a smooth wall (van Driest 1956, J.
//! Aeronaut. Sci. 23:1007): `l = kappa y (1 - exp(-y+ / 26))`, `y` the height above the bed's own
//! zero plane (the integral above), `y+ = y u* / nu` in the driving's wall units. Prandtl's length
//! alone treats the bed as fully rough; a bed of 0.5 mm sand in water has u* D / nu of 10-20, in
//! the smooth-rough transition, where the viscous sublayer is not yet broken up. The two bracket
//! the transitional bed (docs/validation/mobile-bed-family.md, "The viscous sublayer").
//!
//! Between them, the sublayer of a sand-roughened wall: Cebeci & Chang (1978, AIAA J.
//! 16(7):730) moved the damping's wall down by `Δy+ = 0.9 (sqrt(ks+) - ks+ exp(-ks+/6))`
//! ([`rough_wall_shift`]), fitted to Nikuradse's (1933) pipes of packed sand: with it a mixing
//! length gives his roughness function across the transition, from the smooth wall at
//! ks+ < 4.5 to `B = 8.5` in `u+ = ln(y/ks)/kappa + B` once fully rough. Their length is
//! `kappa (y + Δy)` damped by `1 - exp(-(y+ + Δy+)/26)`; over grains whose drag the flow feels
//! the bed's own zero plane already stands where the sand's displacement does and its drag
//! carries the stress, so here the shift enters the damping only: `l = kappa y (1 -
//! exp(-(y+ + Δy+)/26))`, zero inside the bed, van Driest's at ks+ < 4.5 and Prandtl's as
//! ks+ grows. The shift is fixed by flow measurements over sand, not by any rate of transport.

use super::smagorinsky::strain_rate_magnitude;
use nalgebra::Matrix3;

/// Eddy viscosity [m^2/s] of mixing length `l` [m] for the gradient tensor `g` [1/s].
#[inline(always)]
pub fn mixing_length_viscosity(g: &Matrix3<f64>, l: f64) -> f64 {
    l * l * strain_rate_magnitude(g)
}

/// Van Driest's damping constant `A+` for Prandtl's mixing length, his fit of the smooth-wall
/// law of the wall (van Driest 1956). The LES's Smagorinsky damping keeps the usual 25.
pub const MIXING_LENGTH_A_PLUS: f64 = 26.0;

/// Van Driest's damping factor `1 - exp(-y+ / A+)` of a mixing length at the height `y` [m]
/// above a wall of viscous length `nu / u*` `viscous_length` [m] (van Driest 1956).
#[inline]
pub fn van_driest_factor(y: f64, viscous_length: f64) -> f64 {
    1.0 - (-y / (viscous_length * MIXING_LENGTH_A_PLUS)).exp()
}

/// Cebeci & Chang's (1978) shift `Δy+` [wall units] of the damping's wall under a
/// sand roughness of `ks+` [wall units], their fit of Nikuradse's (1933) sand-roughened pipes;
/// zero at and below ks+ = 4.535, where the fit crosses zero (a hydraulically smooth wall).
/// They fitted it up to ks+ = 2000.
pub fn rough_wall_shift(ks_plus: f64) -> f64 {
    if ks_plus <= 4.535 { 0.0 } else { 0.9 * (ks_plus.sqrt() - ks_plus * (-ks_plus / 6.0).exp()) }
}

/// The damping of a mixing length next to the bed: van Driest's over a smooth wall, its wall
/// moved down by Cebeci & Chang's shift over a sand-roughened one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallDamping {
    /// The driving's viscous length `nu / u*` [m].
    pub viscous_length: f64,
    /// How far below the bed's zero plane the damping's wall lies [m]; zero: a smooth wall.
    pub shift: f64,
}

impl WallDamping {
    /// Van Driest's damping of a smooth wall, in wall units of `viscous_length` [m].
    pub fn smooth(viscous_length: f64) -> Self {
        WallDamping { viscous_length, shift: 0.0 }
    }

    /// The damping under a sand roughness `ks` [m] ([`rough_wall_shift`]).
    pub fn sand(viscous_length: f64, ks: f64) -> Self {
        WallDamping { viscous_length, shift: rough_wall_shift(ks / viscous_length) * viscous_length }
    }

    /// The factor [-] at the height `y` [m] above the bed's zero plane.
    #[inline]
    pub fn factor(&self, y: f64) -> f64 {
        van_driest_factor(y + self.shift, self.viscous_length)
    }
}

/// The mixing length [m] at each level's centre for the levels' fluid fractions `fluid` [-]
/// ([`crate::les::fluid_fraction::level_fractions`], the solid fraction `1 - fluid`)
/// between the heights `z_faces` [m] over a bed of packing `packing` [-] (see the module),
/// damped by `damping` where given.
pub fn mixing_lengths(fluid: &[f64], z_faces: &[f64], packing: f64, damping: Option<WallDamping>) -> Vec<f64> {
    let kappa = crate::fluid::KARMAN;
    let mut below = 0.0;
    fluid
        .iter()
        .enumerate()
        .map(|(k, &eps)| {
            let open = (packing - (1.0 - eps)).max(0.0) / packing;
            let half = 0.5 * (z_faces[k + 1] - z_faces[k]);
            let at_centre = below + open * half;
            below += open * 2.0 * half;
            kappa * at_centre * damping.map_or(1.0, |d| d.factor(at_centre))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_length_is_kappa_times_the_height_above_a_full_bed_and_zero_inside_it() {
        // A bed at its packing up to 2 mm, clear water above: l = kappa (z - 2 mm) above it.
        let faces: Vec<f64> = (0..=80).map(|k| k as f64 * 1e-4).collect();
        let packing = 0.58;
        let fluid: Vec<f64> = (0..80).map(|k| if k < 20 { 1.0 - packing } else { 1.0 }).collect();
        let l = mixing_lengths(&fluid, &faces, packing, None);
        for (k, &lk) in l.iter().enumerate() {
            let z = 0.5 * (faces[k] + faces[k + 1]);
            let want = crate::fluid::KARMAN * (z - 2e-3).max(0.0);
            assert!((lk - want).abs() < 1e-15, "level {k}: {lk} against {want}");
        }
        // A looser level (half the packing) lets half its height count.
        let mut loose = fluid.clone();
        loose[19] = 1.0 - 0.5 * packing;
        let l2 = mixing_lengths(&loose, &faces, packing, None);
        assert!((l2[30] - l[30] - crate::fluid::KARMAN * 0.5e-4).abs() < 1e-15);
    }

    #[test]
    fn van_driests_length_grows_as_the_square_of_the_height_in_the_sublayer_and_is_prandtls_far_above() {
        // The same full bed up to 2 mm, a viscous length of 40 um (u* = 0.025 m/s in water).
        let faces: Vec<f64> = (0..=400).map(|k| k as f64 * 2e-5).collect();
        let fluid: Vec<f64> = (0..400).map(|k| if k < 100 { 0.42 } else { 1.0 }).collect();
        let lv = 4e-5;
        let plain = mixing_lengths(&fluid, &faces, 0.58, None);
        let damped = mixing_lengths(&fluid, &faces, 0.58, Some(WallDamping::smooth(lv)));
        for k in 100..400 {
            let y = 0.5 * (faces[k] + faces[k + 1]) - 2e-3;
            let ratio = damped[k] / plain[k];
            // At y+ = A+ the factor is 1 - 1/e; near the bed l -> kappa y^2 / (A+ lv).
            assert!((ratio - (1.0 - (-y / (lv * MIXING_LENGTH_A_PLUS)).exp())).abs() < 1e-12, "level {k}");
            if y < 0.05 * lv * MIXING_LENGTH_A_PLUS {
                let near = crate::fluid::KARMAN * y * y / (lv * MIXING_LENGTH_A_PLUS);
                assert!((damped[k] / near - 1.0).abs() < 0.03, "level {k}: {} against {near}", damped[k]);
            }
        }
        assert!((van_driest_factor(MIXING_LENGTH_A_PLUS * lv, lv) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        assert!((damped[399] / plain[399] - 1.0).abs() < 4e-3, "Prandtl's length 6 mm (y+ 150) above the bed");
        assert_eq!(damped[50], 0.0, "no eddy inside the bed");
    }

    /// `u+` at `y+ = 3000` of Cebeci & Chang's own length `kappa (y+ + Δy+) (1 - exp(-(y+ +
    /// Δy+)/26))` over a wall of roughness `ks+`, the stress `(1 + l+^2 du+/dy+) du+/dy+ = 1`
    /// of a constant-stress layer integrated by the midpoint rule on steps of 1e-3 to 0.1.
    fn cebeci_chang_u_plus(ks_plus: f64) -> f64 {
        let (k, shift) = (crate::fluid::KARMAN, rough_wall_shift(ks_plus));
        let slope = |y: f64| {
            let l = k * (y + shift) * (1.0 - (-(y + shift) / MIXING_LENGTH_A_PLUS).exp());
            if l < 1e-9 { 1.0 } else { 2.0 / (1.0 + (1.0 + 4.0 * l * l).sqrt()) }
        };
        let (mut y, mut u) = (0.0, 0.0);
        while y < 3000.0 - 1e-9 {
            let h = if y < 10.0 {
                1e-3
            } else if y < 100.0 {
                1e-2
            } else {
                0.1
            };
            u += h * slope(y + 0.5 * h);
            y += h;
        }
        u
    }

    #[test]
    fn cebeci_and_changs_shift_gives_nikuradses_sand_from_smooth_to_fully_rough() {
        let k = crate::fluid::KARMAN;
        // Hydraulically smooth below ks+ = 4.535: no shift, the smooth wall's B = 5.0-5.5.
        assert_eq!(rough_wall_shift(4.0), 0.0);
        assert!(rough_wall_shift(4.54).abs() < 1e-3 && rough_wall_shift(4.53) == 0.0, "continuous at 4.535");
        let smooth = cebeci_chang_u_plus(4.0) - 3000f64.ln() / k;
        assert!((5.0..5.5).contains(&smooth), "B = {smooth} over a smooth wall");
        // Fully rough, ks+ >= 70: u+ = ln(y/ks)/kappa + 8.5 (Nikuradse 1933), within 0.3.
        for ks in [70.0, 100.0, 200.0, 300.0] {
            let b = cebeci_chang_u_plus(ks) - (3000.0 / ks).ln() / k;
            assert!((b - 8.5).abs() < 0.3, "ks+ = {ks}: B = {b}");
        }
        // Between, the roughness function rises monotonically with ks+.
        let dbs: Vec<f64> = [5.0, 10.0, 26.0, 44.0, 70.0]
            .iter()
            .map(|&ks| smooth - (cebeci_chang_u_plus(ks) - 3000f64.ln() / k))
            .collect();
        assert!(dbs.windows(2).all(|w| w[1] > w[0]), "{dbs:?}");
        // In the column the shift enters the damping alone: van Driest's at a smooth wall,
        // Prandtl's undamped length as the roughness grows.
        let lv = 4e-5;
        assert_eq!(WallDamping::sand(lv, 4.0 * lv).factor(2e-4), van_driest_factor(2e-4, lv));
        assert!(WallDamping::sand(lv, 2000.0 * lv).factor(0.0) > 0.75, "ks+ = 2000: 1 - exp(-40/26) at the zero plane");
        assert!(
            WallDamping::sand(lv, 44.0 * lv).factor(0.0) > 0.2 && WallDamping::sand(lv, 44.0 * lv).factor(0.0) < 0.21
        );
    }
}
