//! The velocity-gradient tensor `g_ij = d u_i / d x_j` [1/s] at cell centres, from the staggered
//! field: diagonal terms as exact centred differences across the cell, off-diagonal ones as
//! central differences of the velocity averaged to the neighbouring centres, with the wall
//! ghosts at the ends of each column. Closures and the vorticity at the grains read it.

use super::grid::{Grid, Neighbours};
use super::projection::Velocity;
use super::walls::Walls;
use nalgebra::Matrix3;

/// The gradient tensor at the centre of cell (i, j, k).
pub fn velocity_gradient(
    g: &Grid,
    nb: &Neighbours,
    walls: &Walls,
    vel: &Velocity,
    i: usize,
    j: usize,
    k: usize,
) -> Matrix3<f64> {
    let [nx, ny, nz] = g.n;
    let plane = g.plane();
    let id = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let (ie, iw, jn, js) = (nb.xp[i], nb.xm[i], nb.yp[j], nb.ym[j]);
    let (u, v, w) = (&vel.u, &vel.v, &vel.w);
    // Velocity components averaged to the centre of cell (i, j, k).
    let uc = |i: usize, j: usize, k: usize| 0.5 * (u[id(i, j, k)] + u[id(nb.xp[i], j, k)]);
    let vc = |i: usize, j: usize, k: usize| 0.5 * (v[id(i, j, k)] + v[id(i, nb.yp[j], k)]);
    let wc = |i: usize, j: usize, k: usize| 0.5 * (w[id(i, j, k)] + w[id(i, j, k) + plane]);
    let c = id(i, j, k);
    // d/dz of a horizontal component from the centres above and below (ghosts at the walls).
    let ddz = |comp: usize, f: &dyn Fn(usize, usize, usize) -> f64| {
        let here = f(i, j, k);
        let zc = g.z_centre(k);
        let (above, z_above) = if k + 1 < nz {
            (f(i, j, k + 1), g.z_centre(k + 1))
        } else {
            (walls.top.ghost(comp, here), 2.0 * g.z_faces[nz] - zc)
        };
        let (below, z_below) =
            if k > 0 { (f(i, j, k - 1), g.z_centre(k - 1)) } else { (walls.bottom.ghost(comp, here), -zc) };
        (above - below) / (z_above - z_below)
    };
    Matrix3::new(
        (u[id(ie, j, k)] - u[c]) / g.dx,
        (uc(i, jn, k) - uc(i, js, k)) / (2.0 * g.dy),
        ddz(0, &uc),
        (vc(ie, j, k) - vc(iw, j, k)) / (2.0 * g.dx),
        (v[id(i, jn, k)] - v[c]) / g.dy,
        ddz(1, &vc),
        (wc(ie, j, k) - wc(iw, j, k)) / (2.0 * g.dx),
        (wc(i, jn, k) - wc(i, js, k)) / (2.0 * g.dy),
        (w[c + plane] - w[c]) / g.dz(k),
    )
}

/// Vorticity `curl u` [1/s] from a gradient tensor.
pub fn vorticity(gr: &Matrix3<f64>) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(gr[(2, 1)] - gr[(1, 2)], gr[(0, 2)] - gr[(2, 0)], gr[(1, 0)] - gr[(0, 1)])
}

/// The velocity averaged to cell centres, computed once so that the gradient at every cell
/// reads neighbours instead of re-averaging them.
#[derive(Clone, Debug, Default)]
pub struct Centred {
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub w: Vec<f64>,
}

impl Centred {
    pub fn of(g: &Grid, nb: &Neighbours, vel: &Velocity) -> Centred {
        let [nx, ny, nz] = g.n;
        let plane = g.plane();
        let mut c = Centred { u: vec![0.0; g.cells()], v: vec![0.0; g.cells()], w: vec![0.0; g.cells()] };
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let n = i + nx * (j + ny * k);
                    c.u[n] = 0.5 * (vel.u[n] + vel.u[nb.xp[i] + nx * (j + ny * k)]);
                    c.v[n] = 0.5 * (vel.v[n] + vel.v[i + nx * (nb.yp[j] + ny * k)]);
                    c.w[n] = 0.5 * (vel.w[n] + vel.w[n + plane]);
                }
            }
        }
        c
    }

    /// The gradient tensor at the centre of cell (i, j, k); the same values as
    /// [`velocity_gradient`], from the precomputed averages.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn gradient(
        &self,
        g: &Grid,
        nb: &Neighbours,
        walls: &Walls,
        vel: &Velocity,
        i: usize,
        j: usize,
        k: usize,
    ) -> Matrix3<f64> {
        let [nx, ny, nz] = g.n;
        let plane = g.plane();
        let c = i + nx * (j + ny * k);
        let (ie, iw, jn, js) = (nb.xp[i], nb.xm[i], nb.yp[j], nb.ym[j]);
        let row = nx * (j + ny * k);
        let x = |a: &[f64]| (a[ie + row] - a[iw + row]) / (2.0 * g.dx);
        let y = |a: &[f64]| (a[i + nx * (jn + ny * k)] - a[i + nx * (js + ny * k)]) / (2.0 * g.dy);
        let zc = g.z_centre(k);
        let (z_above, z_below) = (
            if k + 1 < nz { g.z_centre(k + 1) } else { 2.0 * g.z_faces[nz] - zc },
            if k > 0 { g.z_centre(k - 1) } else { -zc },
        );
        let z = |a: &[f64], comp: usize| {
            let here = a[c];
            let above = if k + 1 < nz { a[c + plane] } else { walls.top.ghost(comp, here) };
            let below = if k > 0 { a[c - plane] } else { walls.bottom.ghost(comp, here) };
            (above - below) / (z_above - z_below)
        };
        Matrix3::new(
            (vel.u[ie + row] - vel.u[c]) / g.dx,
            y(&self.u),
            z(&self.u, 0),
            x(&self.v),
            (vel.v[i + nx * (jn + ny * k)] - vel.v[c]) / g.dy,
            z(&self.v, 1),
            x(&self.w),
            y(&self.w),
            (vel.w[c + plane] - vel.w[c]) / g.dz(k),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precomputed_centres_give_the_same_gradient_bit_for_bit() {
        let g = Grid::channel([6, 5, 7], [1.0, 0.7, 0.4], 1.3);
        let nb = g.neighbours();
        let mut rng = crate::rng::SplitMix64::new(2);
        let mut vel = Velocity::zeros(&g);
        for x in vel.u.iter_mut().chain(vel.v.iter_mut()).chain(vel.w.iter_mut()) {
            *x = rng.uniform(-1.0, 1.0);
        }
        let walls =
            Walls { bottom: crate::les::Wall::RESTING, top: crate::les::Wall::NoSlip { velocity: [0.3, -0.1] } };
        let c = Centred::of(&g, &nb, &vel);
        for k in 0..7 {
            for j in 0..5 {
                for i in 0..6 {
                    assert_eq!(
                        c.gradient(&g, &nb, &walls, &vel, i, j, k),
                        velocity_gradient(&g, &nb, &walls, &vel, i, j, k)
                    );
                }
            }
        }
    }
}
