//! The velocity-gradient tensor `g_ij = d u_i / d x_j` [1/s] at cell centres, from the staggered
//! field: diagonal terms as exact centred differences across the cell, off-diagonal ones as
//! central differences of the velocity averaged to the neighbouring centres, with the wall
//! ghosts at the ends of each column. Closures and the vorticity at the grains read it.

use super::grid::{Grid, Neighbours, along_x};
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

/// The wall ghosts of the centred u and v for one row at the bottom and top of the columns,
/// kept so that the gradient's rows are all slices.
#[derive(Clone, Debug, Default)]
pub struct GhostRows {
    bottom: [Vec<f64>; 2],
    top: [Vec<f64>; 2],
}

/// What the gradient at the cells of one row along x reads: rows of the staggered velocity and
/// of its centre averages, each of `nx` values, and the row's spacings.
pub struct GradientRows<'a> {
    u: &'a [f64],
    v: &'a [f64],
    v_north: &'a [f64],
    w: &'a [f64],
    w_above: &'a [f64],
    /// Centre averages of u, v, w: in the row, the rows north and south, above and below (a
    /// wall's ghost where the column ends).
    cu: [&'a [f64]; 4],
    cv: [&'a [f64]; 3],
    cw: [&'a [f64]; 3],
    dx: f64,
    dy: f64,
    dz: f64,
    /// Height between the centres above and below [m] (ghost centres at the walls).
    dz_span: f64,
}

impl Centred {
    pub fn of(g: &Grid, nb: &Neighbours, vel: &Velocity) -> Centred {
        let mut c = Centred::default();
        c.fill(g, nb, vel);
        c
    }

    /// The centre averages of `vel`, in this storage.
    pub fn fill(&mut self, g: &Grid, nb: &Neighbours, vel: &Velocity) {
        let [nx, ny, nz] = g.n;
        let plane = g.plane();
        for a in [&mut self.u, &mut self.v, &mut self.w] {
            a.resize(g.cells(), 0.0);
        }
        for k in 0..nz {
            for j in 0..ny {
                let r = g.row(j, k);
                let (u, v, v_north) = (&vel.u[r.clone()], &vel.v[r.clone()], &vel.v[g.row(nb.yp[j], k)]);
                let (w, w_above) = (&vel.w[r.clone()], &vel.w[r.start + plane..r.end + plane]);
                let (cu, cv, cw) = (&mut self.u[r.clone()], &mut self.v[r.clone()], &mut self.w[r]);
                along_x!(nx, |i, ie, _iw| {
                    cu[i] = 0.5 * (u[i] + u[ie]);
                    cv[i] = 0.5 * (v[i] + v_north[i]);
                    cw[i] = 0.5 * (w[i] + w_above[i]);
                });
            }
        }
    }

    /// The rows the gradient at the cells of row (j, k) reads, the wall ghosts written into
    /// `ghosts` where the column ends.
    #[allow(clippy::too_many_arguments)]
    pub fn rows<'a>(
        &'a self,
        g: &Grid,
        nb: &Neighbours,
        walls: &Walls,
        vel: &'a Velocity,
        j: usize,
        k: usize,
        ghosts: &'a mut GhostRows,
    ) -> GradientRows<'a> {
        let nz = g.n[2];
        let (r, rn, rs) = (g.row(j, k), g.row(nb.yp[j], k), g.row(nb.ym[j], k));
        for (wall, ghosts, at_wall) in
            [(&walls.top, &mut ghosts.top, k + 1 == nz), (&walls.bottom, &mut ghosts.bottom, k == 0)]
        {
            if at_wall {
                for (c, (ghost, a)) in ghosts.iter_mut().zip([&self.u, &self.v]).enumerate() {
                    ghost.resize(r.len(), 0.0);
                    wall.ghost_row(c, &a[r.clone()], ghost);
                }
            }
        }
        let ghosts = &*ghosts;
        let above = |a: &'a [f64], c: usize| if k + 1 < nz { &a[g.row(j, k + 1)] } else { &ghosts.top[c][..] };
        let below = |a: &'a [f64], c: usize| if k > 0 { &a[g.row(j, k - 1)] } else { &ghosts.bottom[c][..] };
        let zc = g.z_centre(k);
        let (z_above, z_below) = (
            if k + 1 < nz { g.z_centre(k + 1) } else { 2.0 * g.z_faces[nz] - zc },
            if k > 0 { g.z_centre(k - 1) } else { 2.0 * g.floor() - zc },
        );
        GradientRows {
            u: &vel.u[r.clone()],
            v: &vel.v[r.clone()],
            v_north: &vel.v[rn.clone()],
            w: &vel.w[r.clone()],
            w_above: &vel.w[g.row(j, k + 1)],
            cu: [&self.u[rn.clone()], &self.u[rs.clone()], above(&self.u, 0), below(&self.u, 0)],
            cv: [&self.v[r.clone()], above(&self.v, 1), below(&self.v, 1)],
            cw: [&self.w[r], &self.w[rn], &self.w[rs]],
            dx: g.dx,
            dy: g.dy,
            dz: g.dz(k),
            dz_span: z_above - z_below,
        }
    }
}

impl GradientRows<'_> {
    /// The gradient tensor at the centre of cell `i` of the row, `ie` and `iw` its east and
    /// west neighbours: diagonal terms as exact differences across the cell, off-diagonal ones
    /// as central differences of the centre averages, with the wall ghosts at the ends of each
    /// column.
    #[inline(always)]
    pub fn at(&self, i: usize, ie: usize, iw: usize) -> Matrix3<f64> {
        let [cu_n, cu_s, cu_a, cu_b] = self.cu;
        let [cv, cv_a, cv_b] = self.cv;
        let [cw, cw_n, cw_s] = self.cw;
        Matrix3::new(
            (self.u[ie] - self.u[i]) / self.dx,
            (cu_n[i] - cu_s[i]) / (2.0 * self.dy),
            (cu_a[i] - cu_b[i]) / self.dz_span,
            (cv[ie] - cv[iw]) / (2.0 * self.dx),
            (self.v_north[i] - self.v[i]) / self.dy,
            (cv_a[i] - cv_b[i]) / self.dz_span,
            (cw[ie] - cw[iw]) / (2.0 * self.dx),
            (cw_n[i] - cw_s[i]) / (2.0 * self.dy),
            (self.w_above[i] - self.w[i]) / self.dz,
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
        let mut ghosts = GhostRows::default();
        for k in 0..7 {
            let gr = centred.rows(&g, &nb, &walls, &vel, 3, k, &mut ghosts).at(2, 3, 1);
            let mut expected = Matrix3::zeros();
            expected[(0, 2)] = top / h;
            assert!((gr - expected).abs().max() < 1e-13, "level {k}: {gr}");
            assert!((vorticity(&gr) - nalgebra::Vector3::new(0.0, top / h, 0.0)).norm() < 1e-13);
        }
    }
}
