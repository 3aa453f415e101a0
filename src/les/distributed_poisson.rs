//! The pressure Poisson solve of [`super::poisson`] over MPI ranks: each rank holds a column
//! brick of the grid (a range of x and of y, every level), and the solve moves the data through
//! pencils by global redistributions, the 2D-decomposition approach of 2DECOMP&FFT and CaNS:
//! x pencils for the transforms in x, y pencils for those in y, z pencils for the wall-normal
//! Thomas sweeps, and back ([`super::pencils`] holds the layout). Every value goes through the same operations in the same order as
//! in the one-process solver, so the result is the same to the bit on any process grid:
//!
//! - two real levels travel as one complex plane, as in the serial solver, and the Hermitian
//!   unpacking finds each mode's mirror on its own rank;
//! - the volume mean is summed from whole x rows (on the x pencils) gathered to every rank, then
//!   added level by level in the serial order; each row's sum is nonzero on one rank only, so the
//!   reduction adds zeros to it and cannot round.

use super::grid::Grid;
use super::pencils::{Pencils, Share, Stage};
use super::poisson::{row_sum, thomas_factors};
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::ops::Range;
use std::sync::Arc;

/// The distributed solver of one grid on one process grid `px x py`.
pub struct DistributedPoisson {
    grid: Grid,
    rank: usize,
    layout: Pencils,
    fx: (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>),
    fy: (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>),
    lower: Vec<f64>,
    inv_pivot: Vec<f64>,
    sweep: Vec<f64>,
}

impl DistributedPoisson {
    /// The solver for `grid` over `px x py` ranks; this process is `rank`. An error names the
    /// limit a pencil would break ([`Pencils::new`]).
    pub fn new(grid: &Grid, px: usize, py: usize, rank: usize) -> Result<Self, String> {
        let [nx, ny, _] = grid.n;
        let layout = Pencils::new(grid.n, px, py)?;
        // Planned in the serial solver's order, so that each length gets the same algorithm.
        let mut planner = FftPlanner::new();
        let fx = (planner.plan_fft_forward(nx), planner.plan_fft_inverse(nx));
        let fy = (planner.plan_fft_forward(ny), planner.plan_fft_inverse(ny));
        let (lower, inv_pivot, sweep) = thomas_factors(grid);
        Ok(DistributedPoisson { grid: grid.clone(), rank, layout, fx, fy, lower, inv_pivot, sweep })
    }

    /// Where the data lie at each stage.
    pub fn layout(&self) -> &Pencils {
        &self.layout
    }

    /// The x and y cell ranges of this rank's columns (every level).
    pub fn brick(&self) -> [Range<usize>; 2] {
        self.layout.brick(self.rank)
    }

    /// Solves `laplacian(p) = f` as [`PoissonSolver::solve`] does: `f` and the result are this
    /// rank's columns, x fastest, then y, then z. Collective: every rank of `world` calls it.
    pub fn solve(&self, world: &SimpleCommunicator, f: &[f64]) -> Vec<f64> {
        let [nx, ny, nz] = self.grid.n;
        let me = self.rank;
        let (lv, pr) = (&self.layout.levels.0[me], &self.layout.pairs.0[me]);
        assert_eq!(f.len(), lv.len(), "rank {me}: the right-hand side is not its brick");
        let zero = Complex::new(0.0, 0.0);
        // Two levels as one complex plane: 2m + i (2m + 1).
        let mut z = vec![zero; pr.len()];
        for &m in &pr.axes[2] {
            for &j in &pr.axes[1] {
                for &i in &pr.axes[0] {
                    let im = if 2 * m + 1 < nz { f[lv.at(i, j, 2 * m + 1)] } else { 0.0 };
                    z[pr.at(i, j, m)] = Complex::new(f[lv.at(i, j, 2 * m)], im);
                }
            }
        }
        let mut z = redistribute(world, me, &self.layout.pairs, &self.layout.x_pencils, &z);
        transform(&*self.fx.0, &mut z);
        let mut z = redistribute(world, me, &self.layout.x_pencils, &self.layout.y_pairs, &z);
        transform(&*self.fy.0, &mut z);
        // Unpack: F_a(q) = (Z(q) + conj Z(-q)) / 2, F_b(q) = (Z(q) - conj Z(-q)) / 2i.
        let (yp, yl) = (&self.layout.y_pairs.0[me], &self.layout.y_levels.0[me]);
        let mut spectra = vec![zero; yl.len()];
        for &m in &yp.axes[2] {
            for &i in &yp.axes[0] {
                for j in 0..ny {
                    let (zq, zm) = (z[yp.at(i, j, m)], z[yp.at((nx - i) % nx, (ny - j) % ny, m)].conj());
                    spectra[yl.at(i, j, 2 * m)] = (zq + zm) * 0.5;
                    if 2 * m + 1 < nz {
                        spectra[yl.at(i, j, 2 * m + 1)] = (zq - zm) * Complex::new(0.0, -0.5);
                    }
                }
            }
        }
        let mut columns = redistribute(world, me, &self.layout.y_levels, &self.layout.z_pencils, &spectra);
        self.sweep_columns(&mut columns);
        let spectra = redistribute(world, me, &self.layout.z_pencils, &self.layout.y_levels, &columns);
        let mut z = vec![zero; yp.len()];
        for &m in &yp.axes[2] {
            for &i in &yp.axes[0] {
                for j in 0..ny {
                    let a = spectra[yl.at(i, j, 2 * m)];
                    let b = if 2 * m + 1 < nz { spectra[yl.at(i, j, 2 * m + 1)] } else { zero };
                    z[yp.at(i, j, m)] = a + b * Complex::new(0.0, 1.0);
                }
            }
        }
        transform(&*self.fy.1, &mut z);
        let mut z = redistribute(world, me, &self.layout.y_pairs, &self.layout.x_pencils, &z);
        transform(&*self.fx.1, &mut z);
        // Scaled, and each whole x row summed here, where the rows lie whole.
        let norm = 1.0 / (nx * ny) as f64;
        let xp = &self.layout.x_pencils.0[me];
        let mut sums = vec![0.0; ny * nz];
        for &m in &xp.axes[2] {
            for &j in &xp.axes[1] {
                let row = xp.at(0, j, m)..xp.at(0, j, m) + nx;
                let (a, b): (Vec<f64>, Vec<f64>) = z[row.clone()].iter().map(|c| (c.re * norm, c.im * norm)).unzip();
                for (n, c) in z[row].iter_mut().enumerate() {
                    *c = Complex::new(a[n], b[n]);
                }
                sums[j + ny * 2 * m] = row_sum(&a);
                if 2 * m + 1 < nz {
                    sums[j + ny * (2 * m + 1)] = row_sum(&b);
                }
            }
        }
        let mut all = vec![0.0; ny * nz];
        world.all_reduce_into(&sums[..], &mut all[..], mpi::collective::SystemOperation::sum());
        let z = redistribute(world, me, &self.layout.x_pencils, &self.layout.pairs, &z);
        let g = &self.grid;
        let volume: f64 = (0..nz).map(|k| g.dz(k)).sum::<f64>() * (nx * ny) as f64;
        let mut weighted = 0.0;
        for k in 0..nz {
            let dz = g.dz(k);
            for j in 0..ny {
                weighted += all[j + ny * k] * dz;
            }
        }
        let mean = weighted / volume;
        let mut p = vec![0.0; lv.len()];
        for &m in &pr.axes[2] {
            for &j in &pr.axes[1] {
                for &i in &pr.axes[0] {
                    let c = z[pr.at(i, j, m)];
                    p[lv.at(i, j, 2 * m)] = c.re - mean;
                    if 2 * m + 1 < nz {
                        p[lv.at(i, j, 2 * m + 1)] = c.im - mean;
                    }
                }
            }
        }
        p
    }

    /// The Thomas sweeps of every wavenumber pair this rank's z pencil holds, with the serial
    /// solver's factors and its operations in its order; the mean mode's first row pinned.
    fn sweep_columns(&self, columns: &mut [Complex<f64>]) {
        let [nx, ny, nz] = self.grid.n;
        let plane = nx * ny;
        let zp = &self.layout.z_pencils.0[self.rank];
        let (lower, inv_pivot, sweep) = (&self.lower, &self.inv_pivot, &self.sweep);
        for &i in &zp.axes[0] {
            for &j in &zp.axes[1] {
                let q = j + ny * i;
                let c0 = zp.at(i, j, 0);
                let v = &mut columns[c0..c0 + nz];
                if q == 0 {
                    v[0] = Complex::new(0.0, 0.0);
                }
                v[0] *= inv_pivot[q];
                for k in 1..nz {
                    let b = v[k - 1];
                    v[k] = (v[k] - b * lower[k]) * inv_pivot[q + plane * k];
                }
                for k in (0..nz - 1).rev() {
                    let up = v[k + 1];
                    v[k] -= up * sweep[q + plane * k];
                }
            }
        }
    }
}

/// Transforms every contiguous line of `data` (the plan's length each) in place.
fn transform(fft: &dyn Fft<f64>, data: &mut [Complex<f64>]) {
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    fft.process_with_scratch(data, &mut scratch);
}

/// Moves `data` (this rank's share of `from`) to this rank's share of `to`: one all-to-all in
/// which each pair of ranks sends the values both own, in increasing z, then y, then x.
fn redistribute(
    world: &SimpleCommunicator,
    me: usize,
    from: &Stage,
    to: &Stage,
    data: &[Complex<f64>],
) -> Vec<Complex<f64>> {
    let ranks = from.0.len();
    let (mine, wanted) = (&from.0[me], &to.0[me]);
    let walk = |a: &Share, b: &Share, mut visit: Box<dyn FnMut(usize, usize, usize) + '_>| {
        let [xs, ys, zs] = a.common(b);
        for &k in &zs {
            for &j in &ys {
                for &i in &xs {
                    visit(i, j, k);
                }
            }
        }
    };
    let (mut send, mut send_counts) = (Vec::with_capacity(2 * data.len()), Vec::with_capacity(ranks));
    for s in 0..ranks {
        let before = send.len();
        walk(
            mine,
            &to.0[s],
            Box::new(|i, j, k| {
                let c = data[mine.at(i, j, k)];
                send.extend([c.re, c.im]);
            }),
        );
        send_counts.push((send.len() - before) as mpi::Count);
    }
    let recv_counts: Vec<mpi::Count> = (0..ranks)
        .map(|s| 2 * from.0[s].common(wanted).iter().map(Vec::len).product::<usize>() as mpi::Count)
        .collect();
    let displacements = |counts: &[mpi::Count]| {
        counts.iter().scan(0, |at, &c| Some(std::mem::replace(at, *at + c))).collect::<Vec<mpi::Count>>()
    };
    let (send_displs, recv_displs) = (displacements(&send_counts), displacements(&recv_counts));
    let mut recv = vec![0.0; recv_counts.iter().sum::<mpi::Count>() as usize];
    {
        let sent = Partition::new(&send[..], &send_counts[..], &send_displs[..]);
        let mut got = PartitionMut::new(&mut recv[..], &recv_counts[..], &recv_displs[..]);
        world.all_to_all_varcount_into(&sent, &mut got);
    }
    let mut out = vec![Complex::new(0.0, 0.0); wanted.len()];
    let mut at = 0;
    for s in 0..ranks {
        walk(
            &from.0[s],
            wanted,
            Box::new(|i, j, k| {
                out[wanted.at(i, j, k)] = Complex::new(recv[at], recv[at + 1]);
                at += 2;
            }),
        );
    }
    out
}
