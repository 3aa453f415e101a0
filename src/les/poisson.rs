//! Direct solver of the pressure Poisson equation on the staggered grid: the exact inverse of
//! the discrete second-order Laplacian, by FFT in x and y (modified wavenumbers
//! `-(2/dx^2)(1 - cos(2 pi i/n))`) and one tridiagonal solve in z per wavenumber pair, with
//! homogeneous Neumann conditions at both walls (CaNS, Costa 2018). No iteration.

use super::grid::Grid;
use super::tridiagonal::solve_tridiagonal;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

/// The discrete Laplacian of a cell-centred field `p` (x fastest), with zero normal gradient at
/// the walls: the operator the solver inverts.
pub fn laplacian(g: &Grid, p: &[f64]) -> Vec<f64> {
    let [nx, ny, nz] = g.n;
    let mut out = vec![0.0; g.cells()];
    for k in 0..nz {
        let dz = g.dz(k);
        for j in 0..ny {
            for i in 0..nx {
                let c = p[g.idx(i, j, k)];
                let xx = (p[g.idx((i + 1) % nx, j, k)] - 2.0 * c + p[g.idx((i + nx - 1) % nx, j, k)]) / (g.dx * g.dx);
                let yy = (p[g.idx(i, (j + 1) % ny, k)] - 2.0 * c + p[g.idx(i, (j + ny - 1) % ny, k)]) / (g.dy * g.dy);
                let up = if k + 1 < nz { (p[g.idx(i, j, k + 1)] - c) / g.dz_centres(k + 1) } else { 0.0 };
                let down = if k > 0 { (c - p[g.idx(i, j, k - 1)]) / g.dz_centres(k) } else { 0.0 };
                out[g.idx(i, j, k)] = xx + yy + (up - down) / dz;
            }
        }
    }
    out
}

/// Plans and coefficients for one grid, reused every solve.
pub struct PoissonSolver {
    grid: Grid,
    fx: (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>),
    fy: (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>),
    lambda_x: Vec<f64>,
    lambda_y: Vec<f64>,
    lower: Vec<f64>,
    diag: Vec<f64>,
    upper: Vec<f64>,
    work: Vec<Complex<f64>>,
}

impl PoissonSolver {
    pub fn new(grid: &Grid) -> Self {
        let [nx, ny, nz] = grid.n;
        let mut planner = FftPlanner::new();
        let modified = |n: usize, h: f64| {
            (0..n).map(|i| -2.0 / (h * h) * (1.0 - (2.0 * PI * i as f64 / n as f64).cos())).collect()
        };
        let lower =
            (0..nz).map(|k| if k > 0 { 1.0 / (grid.dz(k) * grid.dz_centres(k)) } else { 0.0 }).collect::<Vec<_>>();
        let upper = (0..nz)
            .map(|k| if k + 1 < nz { 1.0 / (grid.dz(k) * grid.dz_centres(k + 1)) } else { 0.0 })
            .collect::<Vec<_>>();
        let diag = lower.iter().zip(&upper).map(|(a, c)| -(a + c)).collect();
        PoissonSolver {
            fx: (planner.plan_fft_forward(nx), planner.plan_fft_inverse(nx)),
            fy: (planner.plan_fft_forward(ny), planner.plan_fft_inverse(ny)),
            lambda_x: modified(nx, grid.dx),
            lambda_y: modified(ny, grid.dy),
            lower,
            diag,
            upper,
            work: vec![Complex::new(0.0, 0.0); grid.cells()],
            grid: grid.clone(),
        }
    }

    /// Solves `laplacian(p) = f` and returns the solution of zero volume mean. `f` must have zero
    /// volume integral (the Neumann problem's solvability condition; a projection's divergence
    /// has it to round-off).
    pub fn solve(&mut self, f: &[f64]) -> Vec<f64> {
        let g = &self.grid;
        let [nx, ny, nz] = g.n;
        for (w, v) in self.work.iter_mut().zip(f) {
            *w = Complex::new(*v, 0.0);
        }
        // Rows along x are contiguous; along y, gather each column.
        self.fx.0.process(&mut self.work);
        let mut col = vec![Complex::new(0.0, 0.0); ny];
        let transform_y = |work: &mut [Complex<f64>], col: &mut [Complex<f64>], fft: &Arc<dyn Fft<f64>>| {
            for k in 0..nz {
                for i in 0..nx {
                    for j in 0..ny {
                        col[j] = work[i + nx * (j + ny * k)];
                    }
                    fft.process(col);
                    for j in 0..ny {
                        work[i + nx * (j + ny * k)] = col[j];
                    }
                }
            }
        };
        transform_y(&mut self.work, &mut col, &self.fy.0);
        let mut line = vec![Complex::new(0.0, 0.0); nz];
        let mut scratch = vec![0.0; nz];
        let mut diag = vec![0.0; nz];
        let mut upper = self.upper.clone();
        for j in 0..ny {
            for i in 0..nx {
                let shift = self.lambda_x[i] + self.lambda_y[j];
                for k in 0..nz {
                    diag[k] = self.diag[k] + shift;
                    line[k] = self.work[i + nx * (j + ny * k)];
                }
                let singular = i == 0 && j == 0;
                if singular {
                    // The mean mode of a Neumann problem: pin its first value; the other rows
                    // then fix the rest, and the pinned row holds by solvability.
                    diag[0] = 1.0;
                    upper[0] = 0.0;
                    line[0] = Complex::new(0.0, 0.0);
                }
                solve_tridiagonal(&self.lower, &diag, &upper, &mut line, &mut scratch);
                if singular {
                    upper[0] = self.upper[0];
                }
                for k in 0..nz {
                    self.work[i + nx * (j + ny * k)] = line[k];
                }
            }
        }
        transform_y(&mut self.work, &mut col, &self.fy.1);
        self.fx.1.process(&mut self.work);
        let norm = 1.0 / (nx * ny) as f64;
        let mut p: Vec<f64> = self.work.iter().map(|w| w.re * norm).collect();
        // Zero volume mean.
        let volume: f64 = (0..nz).map(|k| g.dz(k)).sum::<f64>() * (nx * ny) as f64;
        let mean = (0..g.cells()).map(|c| p[c] * g.dz(c / (nx * ny))).sum::<f64>() / volume;
        p.iter_mut().for_each(|v| *v -= mean);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn zero_mean(g: &Grid, p: &mut [f64]) {
        let [nx, ny, _] = g.n;
        let vol: f64 = (0..g.n[2]).map(|k| g.dz(k)).sum::<f64>() * (nx * ny) as f64;
        let mean = (0..g.cells()).map(|c| p[c] * g.dz(c / (nx * ny))).sum::<f64>() / vol;
        p.iter_mut().for_each(|v| *v -= mean);
    }

    #[test]
    fn direct_solver_inverts_the_discrete_laplacian_to_1e_minus_12() {
        for (n, stretch) in [([16, 8, 12], 0.0), ([12, 10, 16], 2.0), ([32, 32, 32], 1.5)] {
            let g = Grid::channel(n, [2.0 * PI, PI, 2.0], stretch);
            let mut rng = SplitMix64::new(7);
            let mut p: Vec<f64> = (0..g.cells()).map(|_| rng.uniform(-1.0, 1.0)).collect();
            zero_mean(&g, &mut p);
            let f = laplacian(&g, &p);
            let mut solver = PoissonSolver::new(&g);
            let q = solver.solve(&f);
            let err = p.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            let residual = laplacian(&g, &q).iter().zip(&f).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            let scale = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
            println!(
                "grid {n:?} stretch {stretch}: max |p - p_exact| = {err:.2e}, residual / max|f| = {:.2e}",
                residual / scale
            );
            assert!(err < 1e-12, "{n:?}: {err}");
            assert!(residual < 1e-12 * scale, "{n:?}: residual {residual}");
        }
    }
}
