//! The wall stress of a bed of grains that the grid does not resolve: the channel's floor stands
//! on the bed's zero plane and carries the stress of the rough-wall log law under the velocity
//! at a cell centre, the equilibrium wall model of large-eddy simulation (Schumann 1975, J.
//! Comput. Phys. 18:376; Grötzbach 1987; the review of Piomelli 2008, Prog. Aerosp. Sci.
//! 44:437), here with the local instantaneous velocity and the law of a rough bed. The level it
//! reads may lie in the log layer a few cells up (Kawai & Larsson 2012, Phys. Fluids 24:015105),
//! where the first cells, which do not resolve their eddies, no longer set the stress.

use crate::fluid::KARMAN;
use crate::fluid::LogLaw;

/// Most secant iterations of [`rough_wall_friction_velocity`]; in logarithms the law's speed is
/// nearly linear in u* (slope between 1, rough, and 2, viscous), so it converges in a handful.
const MAX_ITERATIONS: usize = 40;

/// The friction velocity [m/s] for which the rough-wall law of [`LogLaw::rough_wall`] (the log
/// law with `z0 = nu/(9 u*) + ks/30`, Christoffersen & Jonsson 1985, blended into the viscous
/// sublayer) gives the speed `speed` [m/s] at height `y` > 0 [m] above the zero plane, over a
/// bed of equivalent sand roughness `ks` [m] in a fluid of kinematic viscosity `nu` [m^2/s]: the
/// law the log-law flow prescribes and the near-bed flow is compared with. Zero at rest.
pub fn rough_wall_friction_velocity(speed: f64, y: f64, ks: f64, nu: f64) -> f64 {
    if speed <= 0.0 {
        return 0.0;
    }
    // The secant method on ln U(ln u*) from the fully rough guess.
    let residual = |ln_u: f64| (LogLaw::rough_wall(ln_u.exp(), ks, 0.0, nu).profile(y).0 / speed).ln();
    let mut a = (KARMAN * speed / (1.0 + 30.0 * y / ks.max(f64::MIN_POSITIVE)).ln()).ln();
    let mut b = a + 0.05;
    let (mut ra, mut rb) = (residual(a), residual(b));
    for _ in 0..MAX_ITERATIONS {
        if rb == 0.0 || rb == ra {
            break;
        }
        let c = b - rb * (b - a) / (rb - ra);
        (a, ra) = (b, rb);
        b = c;
        rb = residual(b);
        if (b - a).abs() < 1e-15 {
            break;
        }
    }
    b.exp()
}

/// The kinematic wall shear stress [m^2/s^2] (x, y) of the rough-wall law under the horizontal
/// velocity (`u`, `v`) [m/s] at height `y` [m] above the zero plane: magnitude `u*^2` of
/// [`rough_wall_friction_velocity`], along the velocity.
pub fn rough_wall_stress(u: f64, v: f64, y: f64, ks: f64, nu: f64) -> (f64, f64) {
    let speed = u.hypot(v);
    if speed == 0.0 {
        return (0.0, 0.0);
    }
    let ut = rough_wall_friction_velocity(speed, y, ks, nu);
    let scale = ut * ut / speed;
    (scale * u, scale * v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::LogLaw;

    #[test]
    fn the_friction_velocity_inverts_the_rough_wall_law_to_round_off() {
        let nu = 1.0016e-6 / 0.9982;
        for (ut, ks, y) in [(0.02741, 1.25e-3, 1.1e-4), (0.01, 5e-4, 3e-3), (0.05, 2e-3, 1e-5)] {
            let law = LogLaw::rough_wall(ut, ks, 0.0, nu);
            let speed = law.profile(y).0;
            let got = rough_wall_friction_velocity(speed, y, ks, nu);
            assert!((got / ut - 1.0).abs() < 1e-12, "u* {ut} ks {ks} y {y}: {got}");
        }
    }

    #[test]
    fn the_stress_lies_along_the_velocity_with_magnitude_u_star_squared() {
        let (ks, y, nu) = (1.25e-3, 2e-4, 1e-6);
        let (tx, ty) = rough_wall_stress(0.3, -0.1, y, ks, nu);
        let ut = rough_wall_friction_velocity(0.1f64.hypot(0.3), y, ks, nu);
        assert!((tx.hypot(ty) / (ut * ut) - 1.0).abs() < 1e-14);
        assert!((tx * -0.1 - ty * 0.3).abs() < 1e-18, "parallel to the velocity");
        assert_eq!(rough_wall_stress(0.0, 0.0, y, ks, nu), (0.0, 0.0));
    }

    /// A channel on a rough floor at 2 mm whose every level holds the rough-wall law of
    /// u* = 0.03 m/s, ks = 1.25 mm, the floor's law reading the first level.
    fn channel_of_the_law() -> (super::super::ChannelFlow, f64, f64) {
        channel_of_the_law_read_at(0)
    }

    /// The same with the floor's law reading level `sample`.
    fn channel_of_the_law_read_at(sample: usize) -> (super::super::ChannelFlow, f64, f64) {
        use super::super::{ChannelFlow, Closure, Driving, Grid, Wall, Walls};
        let (ut, ks, zp, nu) = (0.03, 1.25e-3, 2.0e-3, 1.0e-6);
        let grid = Grid::channel_above(zp, [6, 4, 10], [3e-3, 2e-3, 6e-3], 1.2);
        let walls = Walls { bottom: Wall::Rough { roughness: ks, nu, sample }, top: Wall::FreeSlip };
        let mut flow = ChannelFlow::new(grid, walls, Closure::None, Driving::None, nu);
        let law = LogLaw::rough_wall(ut, ks, zp, nu);
        for c in 0..flow.grid.cells() {
            flow.vel.u[c] = law.profile(flow.grid.z_centre(c / flow.grid.plane()) - zp).0;
        }
        (flow, ut, nu)
    }

    #[test]
    fn a_rough_floor_under_its_own_law_reports_that_laws_friction_velocity() {
        let (flow, ut, _) = channel_of_the_law();
        assert!((flow.grid.floor() - 2.0e-3).abs() < 1e-18 && (flow.grid.top() - 8.0e-3).abs() < 1e-15);
        let got = flow.friction_velocities()[0];
        assert!((got / ut - 1.0).abs() < 1e-12, "{got} vs {ut}");
    }

    #[test]
    fn a_floor_reading_a_higher_level_takes_the_law_at_that_levels_height() {
        // Every level holds the law, so the law read at any level gives its u*; a first level
        // slowed by half leaves the floor's stress as it was when the law reads level 3, and
        // would change it by a factor of about 4 if it read level 0.
        for sample in [1, 3, 6] {
            let (mut flow, ut, _) = channel_of_the_law_read_at(sample);
            let got = flow.friction_velocities()[0];
            assert!((got / ut - 1.0).abs() < 1e-12, "level {sample}: {got} vs {ut}");
            let plane = flow.grid.plane();
            flow.vel.u[..plane].iter_mut().for_each(|u| *u *= 0.5);
            let slowed = flow.friction_velocities()[0];
            assert!((slowed / ut - 1.0).abs() < 1e-12, "level {sample} with the first slowed: {slowed} vs {ut}");
        }
        let (mut flow, ut, _) = channel_of_the_law_read_at(0);
        let plane = flow.grid.plane();
        flow.vel.u[..plane].iter_mut().for_each(|u| *u *= 0.5);
        assert!(flow.friction_velocities()[0] < 0.8 * ut, "the first level's law feels it");
    }

    #[test]
    fn the_first_level_loses_the_law_stress_through_the_floor() {
        // With a constant viscosity the divergence at the first level is the difference of the
        // viscous stress on the face above and the law's u*^2 on the floor, over the cell height.
        let (flow, ut, nu) = channel_of_the_law();
        let g = &flow.grid;
        let nu_e = vec![nu; g.cells()];
        let mut out = super::super::Velocity::zeros(g);
        super::super::stress::stress_divergence(
            g,
            flow.neighbours(),
            &flow.walls,
            &flow.vel,
            &nu_e,
            &mut Default::default(),
            &mut out,
            1,
        );
        let (u0, u1) = (flow.vel.u[g.idx(2, 1, 0)], flow.vel.u[g.idx(2, 1, 1)]);
        let want = (nu * (u1 - u0) / g.dz_centres(1) - ut * ut) / g.dz(0);
        let got = out.u[g.idx(2, 1, 0)];
        assert!((got / want - 1.0).abs() < 1e-10, "{got} vs {want}");
    }
}
