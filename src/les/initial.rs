//! Initial fields: the laminar profile of a driving, and a turbulent mean profile with streaks
//! and seeded noise that trips transition to turbulence in a few tens of `h / u*`.

use super::grid::Grid;
use super::projection::Velocity;
use super::walls::Walls;
use crate::rng::SplitMix64;
use std::f64::consts::PI;

/// Reichardt's (1951, Z. Angew. Math. Mech. 31:208) composite mean velocity `U+` at wall
/// distance `y+`: viscous sublayer, buffer and log layer in one formula (kappa = 0.41).
pub fn reichardt_u_plus(y_plus: f64) -> f64 {
    let kappa = 0.41;
    (1.0 + kappa * y_plus).ln() / kappa + 7.8 * (1.0 - (-y_plus / 11.0).exp() - y_plus / 11.0 * (-y_plus / 3.0).exp())
}

/// Laminar profile of bulk velocity `bulk` [m/s] at height `z` [m] of a channel of height `h`:
/// parabolic between two walls, the lower half of that parabola (doubled height) under a free
/// surface.
pub fn laminar_profile(walls: &Walls, z: f64, h: f64, bulk: f64) -> f64 {
    match (walls.bottom.is_no_slip(), walls.top.is_no_slip()) {
        (true, true) => 6.0 * bulk * z * (h - z) / (h * h),
        (true, false) => 1.5 * bulk * (2.0 * z / h - (z / h).powi(2)),
        (false, true) => 1.5 * bulk * (1.0 - (z / h).powi(2)),
        (false, false) => bulk,
    }
}

/// The mean profile plus perturbations of relative amplitude `amplitude`: streamwise streaks
/// spaced about 100 wall units apart (when `u_tau` is known), streamwise vortices, and noise,
/// all vanishing at no-slip walls. The caller projects the result.
pub fn perturbed(
    g: &Grid,
    walls: &Walls,
    mean: &dyn Fn(f64) -> f64,
    bulk: f64,
    amplitude: f64,
    streak_spacing: f64,
    seed: u64,
) -> Velocity {
    let [nx, ny, nz] = g.n;
    let [lx, ly, h] = g.lengths();
    let modes_y = (ly / streak_spacing).round().max(1.0);
    let beta = 2.0 * PI * modes_y / ly;
    let alpha = 2.0 * PI / lx;
    let envelope = |z: f64| {
        let d = walls.wall_distance(z - g.floor(), h);
        if d.is_finite() { (PI * (d / h).min(0.5)).sin() } else { 1.0 }
    };
    let mut rng = SplitMix64::new(seed);
    let a = amplitude * bulk;
    let mut vel = Velocity::zeros(g);
    for k in 0..nz {
        let zc = g.z_centre(k);
        let e = envelope(zc);
        for j in 0..ny {
            for i in 0..nx {
                let c = g.idx(i, j, k);
                let (xf, xc) = (i as f64 * g.dx, (i as f64 + 0.5) * g.dx);
                let (yf, yc) = (j as f64 * g.dy, (j as f64 + 0.5) * g.dy);
                vel.u[c] =
                    mean(zc) + a * e * ((beta * yc).cos() * (1.0 + 0.5 * (alpha * xf).sin()) + rng.uniform(-0.5, 0.5));
                vel.v[c] = a * e * (0.5 * (alpha * xc).sin() * (beta * yf).sin() + rng.uniform(-0.5, 0.5));
                if k > 0 {
                    let ez = envelope(g.z_faces[k]);
                    vel.w[c] = a * ez * ((beta * yc).sin() * (alpha * xc).cos() + rng.uniform(-0.5, 0.5));
                }
            }
        }
    }
    vel
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reichardt_profile_joins_the_sublayer_and_the_log_law() {
        // U+ = y+ in the sublayer; U+ = ln(y+)/0.41 + 5.2 or so in the log layer (anchors: MKM
        // U+(150) = 18.13).
        assert!((reichardt_u_plus(0.5) / 0.5 - 1.0).abs() < 0.01);
        assert!((reichardt_u_plus(150.0) - 18.13).abs() < 0.3, "{}", reichardt_u_plus(150.0));
    }
}
