//! The pressure projection on the staggered grid: a velocity field is made divergence-free by
//! subtracting the gradient of the solution of `laplacian(phi) = div u`. Because the Laplacian
//! the solver inverts is exactly the divergence of the discrete gradient (with no flux through the
//! walls), the projected field is divergence-free to round-off.

use super::grid::Grid;
use super::poisson::PoissonSolver;

/// A staggered velocity field [m/s]: `u` on x faces (the face at the low-x side of cell i), `v` on
/// y faces, both with the cell layout; `w` on z faces, `n_z + 1` levels, zero at the walls.
#[derive(Clone, Debug, PartialEq)]
pub struct Velocity {
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub w: Vec<f64>,
}

impl Velocity {
    pub fn zeros(g: &Grid) -> Self {
        let plane = g.n[0] * g.n[1];
        Velocity { u: vec![0.0; g.cells()], v: vec![0.0; g.cells()], w: vec![0.0; plane * (g.n[2] + 1)] }
    }
}

/// Index of the z face below cell (i, j, k) (k = n_z is the top wall).
fn wi(g: &Grid, i: usize, j: usize, k: usize) -> usize {
    i + g.n[0] * (j + g.n[1] * k)
}

/// Divergence at the cell centres [1/s].
pub fn divergence(g: &Grid, vel: &Velocity) -> Vec<f64> {
    let [nx, ny, nz] = g.n;
    let mut d = vec![0.0; g.cells()];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = g.idx(i, j, k);
                d[c] = (vel.u[g.idx((i + 1) % nx, j, k)] - vel.u[c]) / g.dx
                    + (vel.v[g.idx(i, (j + 1) % ny, k)] - vel.v[c]) / g.dy
                    + (vel.w[wi(g, i, j, k + 1)] - vel.w[wi(g, i, j, k)]) / g.dz(k);
            }
        }
    }
    d
}

/// Projects `vel` onto divergence-free fields; returns the potential `phi` [m^2/s] whose
/// gradient was removed (the pressure times dt/rho in a projection step).
pub fn project(g: &Grid, solver: &mut PoissonSolver, vel: &mut Velocity) -> Vec<f64> {
    let [nx, ny, nz] = g.n;
    let phi = solver.solve(&divergence(g, vel), 1);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = g.idx(i, j, k);
                vel.u[c] -= (phi[c] - phi[g.idx((i + nx - 1) % nx, j, k)]) / g.dx;
                vel.v[c] -= (phi[c] - phi[g.idx(i, (j + ny - 1) % ny, k)]) / g.dy;
                if k > 0 {
                    vel.w[wi(g, i, j, k)] -= (phi[c] - phi[g.idx(i, j, k - 1)]) / g.dz_centres(k);
                }
            }
        }
    }
    phi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn projection_leaves_divergence_below_1e_minus_12() {
        let g = Grid::channel([16, 12, 20], [2.0, 1.0, 1.0], 1.8);
        let mut rng = SplitMix64::new(11);
        let mut vel = Velocity::zeros(&g);
        for x in vel.u.iter_mut().chain(vel.v.iter_mut()) {
            *x = rng.uniform(-1.0, 1.0);
        }
        let plane = g.n[0] * g.n[1];
        for (n, x) in vel.w.iter_mut().enumerate() {
            // No flow through the walls.
            if n >= plane && n < plane * g.n[2] {
                *x = rng.uniform(-1.0, 1.0);
            }
        }
        let before = divergence(&g, &vel).iter().map(|d| d.abs()).fold(0.0, f64::max);
        let mut solver = PoissonSolver::new(&g);
        project(&g, &mut solver, &mut vel);
        let after = divergence(&g, &vel).iter().map(|d| d.abs()).fold(0.0, f64::max);
        println!("max |div u|: {before:.3e} before, {after:.3e} after projection");
        assert!(after < 1e-12, "{after}");
        // Projecting again changes nothing: the operator is a projection.
        let again = vel.clone();
        project(&g, &mut solver, &mut vel);
        let change = vel.u.iter().zip(&again.u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(change < 1e-12, "{change}");
    }
}
