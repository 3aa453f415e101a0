//! The velocity-gradient tensor `g_ij = d u_i / d x_j` [1/s] at cell centres, from the staggered
//! field: diagonal terms as exact centred differences across the cell, off-diagonal ones as
//! central differences of the velocity averaged to the neighbouring centres, with the wall
//! ghosts at the ends of each column. Closures and the vorticity at the grains read it.

use super::grid::{Grid, Neighbours};
use super::projection::Velocity;
use super::walls::Walls;
use nalgebra::Matrix3;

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

    /// The gradient tensor at the centre of cell (i, j, k): diagonal terms as exact differences
    /// across the cell, off-diagonal ones as central differences of the centre averages, with
    /// the wall ghosts at the ends of each column.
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
    fn gradient_of_couette_shear_is_exact_up_to_both_walls() {
        // u = U z / H between a resting bed and a lid moving at U: du/dz = U/H in every cell,
        // the wall cells included (their ghosts lie on the same line).
        let (h, top) = (0.4, 0.3);
        let g = Grid::channel([6, 5, 7], [1.0, 0.7, h], 1.3);
        let nb = g.neighbours();
        let walls = Walls { bottom: crate::les::Wall::RESTING, top: crate::les::Wall::NoSlip { velocity: [top, 0.0] } };
        let mut vel = Velocity::zeros(&g);
        for c in 0..g.cells() {
            vel.u[c] = top * g.z_centre(c / g.plane()) / h;
        }
        let centred = Centred::of(&g, &nb, &vel);
        for k in 0..7 {
            let gr = centred.gradient(&g, &nb, &walls, &vel, 2, 3, k);
            let mut expected = Matrix3::zeros();
            expected[(0, 2)] = top / h;
            assert!((gr - expected).abs().max() < 1e-13, "level {k}: {gr}");
            assert!((vorticity(&gr) - nalgebra::Vector3::new(0.0, top / h, 0.0)).norm() < 1e-13);
        }
    }
}
