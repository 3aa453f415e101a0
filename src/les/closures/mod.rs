//! Subgrid closures: each gives an eddy viscosity [m^2/s] at a cell centre from the resolved
//! velocity-gradient tensor there. A case chooses one; `none` is a direct simulation.

mod mixing_length;
mod smagorinsky;
mod wakes;
mod wale;

pub use mixing_length::{
    MIXING_LENGTH_A_PLUS, WallDamping, mixing_length_viscosity, mixing_lengths, rough_wall_shift, van_driest_factor,
};
pub use smagorinsky::{SMAGORINSKY_CONSTANT, VAN_DRIEST_A_PLUS, smagorinsky_rough_wall, smagorinsky_van_driest};
pub use wakes::{WAKE_C_EPS, WAKE_C_K, wake_viscosity};
pub use wale::{WALE_CONSTANT, wale};

use super::gradient::{Centred, GhostRows};
use super::grid::along_x;
use super::grid::{Grid, Neighbours};
use super::projection::Velocity;
use super::walls::Walls;

/// The closure of one simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Closure {
    /// No model: the grid must resolve the Kolmogorov scale.
    None,
    /// Smagorinsky (1963) with van Driest (1956) damping toward no-slip walls; toward a rough
    /// wall its length matched to the wall's mixing length (Mason & Thomson 1992).
    Smagorinsky { constant: f64, a_plus: f64 },
    /// Wall-adapting local eddy viscosity (Nicoud & Ducros 1999).
    Wale { constant: f64 },
    /// Prandtl's mixing length grown through a bed of grains of packing `packing` [-], for a
    /// flow averaged over the bed's area ([`mixing_lengths`]); each level's length is the
    /// flow's [`super::ChannelFlow::mixing_lengths`]; damped next to the bed where `damping`
    /// is given.
    MixingLength { packing: f64, damping: Option<WallDamping> },
}

/// Filter width `(dx dy dz)^(1/3)` of layer k [m] (Deardorff 1970).
pub fn filter_width(g: &Grid, k: usize) -> f64 {
    (g.dx * g.dy * g.dz(k)).cbrt()
}

/// Writes the effective viscosity `nu + nu_t` [m^2/s] of every cell into `nu_e`. `u_tau` holds
/// the friction velocities [m/s] of the bottom and top walls, which van Driest damping needs;
/// `lengths` the mixing length [m] of each level for [`Closure::MixingLength`] (zero where
/// absent); `centred` is storage for the centre averages of the velocity.
#[allow(clippy::too_many_arguments)]
pub fn effective_viscosity(
    g: &Grid,
    nb: &Neighbours,
    walls: &Walls,
    vel: &Velocity,
    closure: &Closure,
    nu: f64,
    u_tau: [f64; 2],
    lengths: &[f64],
    nu_e: &mut [f64],
    centred: &mut Centred,
    threads: usize,
) {
    let [nx, ny, nz] = g.n;
    let h = g.height();
    if matches!(closure, Closure::None) {
        nu_e.iter_mut().for_each(|x| *x = nu);
        return;
    }
    let plane = g.plane();
    centred.fill(g, nb, vel);
    let centred = &*centred;
    super::parallel::by_levels(nz, plane, threads, [nu_e], |k0, k1, [out]| {
        let mut ghosts = GhostRows::default();
        for k in k0..k1 {
            let delta = filter_width(g, k);
            let z = g.z_centre(k) - g.floor();
            // Wall units from the nearer no-slip wall.
            let (d_bottom, d_top) = (
                if walls.bottom.is_no_slip() { z } else { f64::INFINITY },
                if walls.top.is_no_slip() { h - z } else { f64::INFINITY },
            );
            let z_plus = if d_bottom <= d_top { d_bottom * u_tau[0] / nu } else { d_top * u_tau[1] / nu };
            // Over a rough floor the length meets the law's mixing length, its z0 of the
            // floor's friction velocity (at rest, the law's ks / 30 alone).
            let rough = match walls.bottom {
                super::walls::Wall::Rough { roughness, .. } if d_bottom <= d_top => Some((
                    z,
                    if u_tau[0] > 0.0 {
                        crate::fluid::LogLaw::roughness_length(u_tau[0], roughness, nu)
                    } else {
                        roughness / 30.0
                    },
                )),
                _ => None,
            };
            for j in 0..ny {
                let o = nx * (j + ny * (k - k0))..nx * (j + ny * (k - k0)) + nx;
                let out = &mut out[o];
                let rows = centred.rows(g, nb, walls, vel, j, k, &mut ghosts);
                // One loop per closure, so that each vectorises.
                match *closure {
                    Closure::None => out.iter_mut().for_each(|x| *x = nu),
                    Closure::Smagorinsky { constant, a_plus } => match rough {
                        None => along_x!(nx, |i, ie, iw| {
                            out[i] = nu + smagorinsky_van_driest(&rows.at(i, ie, iw), delta, constant, z_plus, a_plus);
                        }),
                        Some((y, z0)) => along_x!(nx, |i, ie, iw| {
                            out[i] = nu + smagorinsky_rough_wall(&rows.at(i, ie, iw), delta, constant, y, z0);
                        }),
                    },
                    Closure::Wale { constant } => along_x!(nx, |i, ie, iw| {
                        out[i] = nu + wale(&rows.at(i, ie, iw), delta, constant);
                    }),
                    Closure::MixingLength { .. } => {
                        let l = lengths.get(k).copied().unwrap_or(0.0);
                        along_x!(nx, |i, ie, iw| {
                            out[i] = nu + mixing_length_viscosity(&rows.at(i, ie, iw), l);
                        })
                    }
                }
            }
        }
    });
}

/// Adds the wakes' eddy viscosity [`wake_viscosity`] of size `length` [m] to `nu_e` [m^2/s],
/// each cell's from the work the momentum source `source` [m/s^2] does against the velocity,
/// `-q . u` [W/kg] averaged over the cell's faces. A flow without a source is left as it is.
pub fn add_wake_viscosity(g: &Grid, nb: &Neighbours, vel: &Velocity, source: &Velocity, length: f64, nu_e: &mut [f64]) {
    if source.u.is_empty() {
        return;
    }
    let [nx, ny, nz] = g.n;
    let plane = g.plane();
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = i + nx * (j + ny * k);
                let (e, n, t) = (nb.xp[i] + nx * (j + ny * k), i + nx * (nb.yp[j] + ny * k), c + plane);
                let work = -0.5
                    * (source.u[c] * vel.u[c]
                        + source.u[e] * vel.u[e]
                        + source.v[c] * vel.v[c]
                        + source.v[n] * vel.v[n]
                        + source.w[c] * vel.w[c]
                        + source.w[t] * vel.w[t]);
                nu_e[c] += wake_viscosity(work, length);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::les::Wall;

    /// The effective viscosity of `closure` [m^2/s] in plane Couette flow `u = U z / H`
    /// (resting bed, lid at U) on a stretched grid of `n` cells, with the shear rate U/H [1/s]:
    /// the gradient is that shear in every cell, the walls' cells and the rows' periodic ends
    /// included.
    fn couette_viscosity(
        n: [usize; 3],
        closure: &Closure,
        nu: f64,
        u_tau: [f64; 2],
        threads: usize,
    ) -> (Grid, Vec<f64>, f64) {
        let (h, top) = (0.4, 0.3);
        let g = Grid::channel(n, [1.0, 0.7, h], 1.3);
        let walls = Walls { bottom: Wall::RESTING, top: Wall::NoSlip { velocity: [top, 0.0] } };
        let mut vel = Velocity::zeros(&g);
        for c in 0..g.cells() {
            vel.u[c] = top * g.z_centre(c / g.plane()) / h;
        }
        let mut nu_e = vec![0.0; g.cells()];
        let nb = g.neighbours();
        effective_viscosity(
            &g,
            &nb,
            &walls,
            &vel,
            closure,
            nu,
            u_tau,
            &[],
            &mut nu_e,
            &mut Centred::default(),
            threads,
        );
        (g, nu_e, top / h)
    }

    #[test]
    fn smagorinsky_in_couette_flow_is_cs_delta_damped_squared_times_the_shear_in_every_cell() {
        let (nu, u_tau, cs, a_plus) = (1e-3, [0.02, 0.03], 0.1, 25.0);
        for n in [[6, 5, 7], [1, 2, 3], [9, 4, 2]] {
            for threads in [1, 2] {
                let closure = Closure::Smagorinsky { constant: cs, a_plus };
                let (g, nu_e, shear) = couette_viscosity(n, &closure, nu, u_tau, threads);
                let h = g.z_faces[n[2]];
                for (c, &got) in nu_e.iter().enumerate() {
                    let k = c / g.plane();
                    let z = g.z_centre(k);
                    let z_plus = if z <= h - z { z * u_tau[0] / nu } else { (h - z) * u_tau[1] / nu };
                    let l = cs * filter_width(&g, k) * (1.0 - (-z_plus / a_plus).exp());
                    let want = nu + l * l * shear;
                    assert!((got - want).abs() < 1e-12 * want, "{n:?} cell {c}: {got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn wake_viscosity_of_a_uniform_drag_against_a_uniform_stream_is_the_kernels_in_every_cell() {
        // u = U everywhere, a source -a along x: the drag work a U per unit mass in each cell.
        let g = Grid::channel([4, 3, 5], [1.0, 0.7, 0.4], 1.1);
        let (speed, a, l, nu) = (0.3, 2.0, 5e-4, 1e-6);
        let mut vel = Velocity::zeros(&g);
        vel.u.iter_mut().for_each(|x| *x = speed);
        let mut source = Velocity::zeros(&g);
        source.u.iter_mut().for_each(|x| *x = -a);
        let mut nu_e = vec![nu; g.cells()];
        add_wake_viscosity(&g, &g.neighbours(), &vel, &source, l, &mut nu_e);
        let want = nu + wake_viscosity(a * speed, l);
        for (c, &got) in nu_e.iter().enumerate() {
            assert!((got - want).abs() < 1e-15 * want.max(1.0), "cell {c}: {got} vs {want}");
        }
        // Without a source (no grains in the flow) nothing is added.
        let mut untouched = vec![nu; g.cells()];
        add_wake_viscosity(&g, &g.neighbours(), &vel, &Velocity { u: vec![], v: vec![], w: vec![] }, l, &mut untouched);
        assert!(untouched.iter().all(|&x| x == nu));
    }

    #[test]
    fn wale_in_couette_flow_leaves_the_molecular_viscosity_in_every_cell() {
        // Pure shear: WALE's Sd vanishes, so its eddy viscosity does (Nicoud & Ducros 1999).
        let nu = 1e-3;
        for n in [[6, 5, 7], [1, 2, 3]] {
            let (_, nu_e, _) = couette_viscosity(n, &Closure::Wale { constant: WALE_CONSTANT }, nu, [0.02; 2], 1);
            for (c, &got) in nu_e.iter().enumerate() {
                assert!((got - nu).abs() < 1e-15, "{n:?} cell {c}: {got}");
            }
        }
    }
}
