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
