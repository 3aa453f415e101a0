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
use super::poisson::{row_sum, thomas_factors, volume_mean};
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
    /// Bytes of values this rank sent to other ranks in its last solve (the redistributions'
    /// payload and its part of the mean's reduction).
    sent: std::cell::Cell<usize>,
    /// Storage reused between solves (fresh buffers would fault in their pages every time).
    work: std::cell::RefCell<Work>,
}

/// A solve's buffers: two complex fields that the stages alternate between, and the messages.
#[derive(Default)]
struct Work {
    a: Vec<Complex<f64>>,
    b: Vec<Complex<f64>>,
    send: Vec<f64>,
    recv: Vec<f64>,
    /// The transforms' scratch.
    scratch: Vec<Complex<f64>>,
}

impl DistributedPoisson {
    /// Makes it the solver of `(1/eps_c) div(eps grad p) = f` for a plane-averaged fluid
    /// fraction (None: the plain Laplacian), as [`PoissonSolver::weighted`](super::poisson::PoissonSolver::weighted):
    /// only the z solves change.
    pub fn set_weights(&mut self, eps: Option<super::poisson::Weights>) {
        (self.lower, self.inv_pivot, self.sweep) = thomas_factors(&self.grid, eps);
    }

    /// The solver for `grid` over `px x py` ranks; this process is `rank`. An error names the
    /// limit a pencil would break ([`Pencils::new`]).
    pub fn new(grid: &Grid, px: usize, py: usize, rank: usize) -> Result<Self, String> {
        let [nx, ny, _] = grid.n;
        let layout = Pencils::new(grid.n, px, py)?;
        // Planned in the serial solver's order, so that each length gets the same algorithm.
        let mut planner = FftPlanner::new();
        let fx = (planner.plan_fft_forward(nx), planner.plan_fft_inverse(nx));
        let fy = (planner.plan_fft_forward(ny), planner.plan_fft_inverse(ny));
        let (lower, inv_pivot, sweep) = thomas_factors(grid, None);
        Ok(DistributedPoisson {
            grid: grid.clone(),
            rank,
            layout,
            fx,
            fy,
            lower,
            inv_pivot,
            sweep,
            sent: 0.into(),
            work: Default::default(),
        })
    }

    /// Bytes this rank sent to the others in its last solve, as the messages carried them: the
    /// redistributions' values and the row sums it gave the mean's reduction.
    pub fn bytes_sent(&self) -> usize {
        self.sent.get()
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
        self.sent.set(0);
        let zero = Complex::new(0.0, 0.0);
        let mut work = self.work.borrow_mut();
        let Work { a, b, send, recv, scratch } = &mut *work;
        let mut moved = |from: &Stage, to: &Stage, data: &[Complex<f64>], out: &mut Vec<Complex<f64>>| {
            redistribute(world, me, &self.sent, from, to, data, out, send, recv)
        };
        let z = a;
        // Two levels as one complex plane: 2m + i (2m + 1).
        sized(z, pr.len());
        // Both stored x fastest: whole x runs of the brick.
        let (x0, run) = (pr.axes[0][0], pr.axes[0].len());
        for &m in &pr.axes[2] {
            for &j in &pr.axes[1] {
                let (out, a) = (pr.at(x0, j, m), lv.at(x0, j, 2 * m));
                let (row, fa) = (&mut z[out..out + run], &f[a..a + run]);
                if 2 * m + 1 < nz {
                    let b = lv.at(x0, j, 2 * m + 1);
                    for ((z, a), b) in row.iter_mut().zip(fa).zip(&f[b..b + run]) {
                        *z = Complex::new(*a, *b);
                    }
                } else {
                    for (z, a) in row.iter_mut().zip(fa) {
                        *z = Complex::new(*a, 0.0);
                    }
                }
            }
        }
        let l = &self.layout;
        moved(&l.pairs, &l.x_pencils, z, b);
        transform(&*self.fx.0, b, scratch);
        moved(&l.x_pencils, &l.y_pairs, b, z);
        transform(&*self.fy.0, z, scratch);
        // Unpack: F_a(q) = (Z(q) + conj Z(-q)) / 2, F_b(q) = (Z(q) - conj Z(-q)) / 2i.
        let (yp, yl) = (&self.layout.y_pairs.0[me], &self.layout.y_levels.0[me]);
        let spectra = b;
        sized(spectra, yl.len());
        // Both stored y fastest with every y: whole y rows.
        for &m in &yp.axes[2] {
            for &i in &yp.axes[0] {
                let (here, mirror) = (yp.at(i, 0, m), yp.at((nx - i) % nx, 0, m));
                let a = yl.at(i, 0, 2 * m);
                let b = (2 * m + 1 < nz).then(|| yl.at(i, 0, 2 * m + 1));
                for j in 0..ny {
                    let (zq, zm) = (z[here + j], z[mirror + (ny - j) % ny].conj());
                    spectra[a + j] = (zq + zm) * 0.5;
                    if let Some(b) = b {
                        spectra[b + j] = (zq - zm) * Complex::new(0.0, -0.5);
                    }
                }
            }
        }
        let columns = z;
        moved(&l.y_levels, &l.z_pencils, spectra, columns);
        self.sweep_columns(columns);
        moved(&l.z_pencils, &l.y_levels, columns, spectra);
        let z = columns;
        sized(z, yp.len());
        for &m in &yp.axes[2] {
            for &i in &yp.axes[0] {
                let (here, a) = (yp.at(i, 0, m), yl.at(i, 0, 2 * m));
                let b = (2 * m + 1 < nz).then(|| yl.at(i, 0, 2 * m + 1));
                for j in 0..ny {
                    let b = b.map_or(zero, |b| spectra[b + j]);
                    z[here + j] = spectra[a + j] + b * Complex::new(0.0, 1.0);
                }
            }
        }
        transform(&*self.fy.1, z, scratch);
        let rows = spectra;
        moved(&l.y_pairs, &l.x_pencils, z, rows);
        transform(&*self.fx.1, rows, scratch);
        // Scaled, and each whole x row summed here, where the rows lie whole.
        let norm = 1.0 / (nx * ny) as f64;
        let xp = &self.layout.x_pencils.0[me];
        let mut sums = vec![0.0; ny * nz];
        for &m in &xp.axes[2] {
            for &j in &xp.axes[1] {
                let row = &mut rows[xp.at(0, j, m)..xp.at(0, j, m) + nx];
                for c in row.iter_mut() {
                    *c = Complex::new(c.re * norm, c.im * norm);
                }
                sums[j + ny * 2 * m] = row_sum(row.iter().map(|c| c.re));
                if 2 * m + 1 < nz {
                    sums[j + ny * (2 * m + 1)] = row_sum(row.iter().map(|c| c.im));
                }
            }
        }
        let mut all = vec![0.0; ny * nz];
        world.all_reduce_into(&sums[..], &mut all[..], mpi::collective::SystemOperation::sum());
        if world.size() > 1 {
            self.sent.set(self.sent.get() + std::mem::size_of_val(&sums[..]));
        }
        moved(&l.x_pencils, &l.pairs, rows, z);
        let mean = volume_mean(&self.grid, |j, k| all[j + ny * k]);
        let mut p = vec![0.0; lv.len()];
        for &m in &pr.axes[2] {
            for &j in &pr.axes[1] {
                let (from, a) = (pr.at(x0, j, m), lv.at(x0, j, 2 * m));
                for (p, c) in p[a..a + run].iter_mut().zip(&z[from..from + run]) {
                    *p = c.re - mean;
                }
                if 2 * m + 1 < nz {
                    let b = lv.at(x0, j, 2 * m + 1);
                    for (p, c) in p[b..b + run].iter_mut().zip(&z[from..from + run]) {
                        *p = c.im - mean;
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
        // Stored a level at a time, y fastest: each x wavenumber's run of y is contiguous here
        // and in the factors (`q = j + n_y i`).
        let (xs, y0, run) = (&zp.axes[0], zp.axes[1][0], zp.axes[1].len());
        let level = xs.len() * run;
        if xs[0] == 0 && y0 == 0 {
            columns[zp.at(0, 0, 0)] = Complex::new(0.0, 0.0);
        }
        for k in 0..nz {
            for (n, &i) in xs.iter().enumerate() {
                let (d0, q0) = (k * level + n * run, y0 + ny * i + plane * k);
                for t in 0..run {
                    let m = inv_pivot[q0 + t];
                    if k == 0 {
                        columns[d0 + t] *= m;
                    } else {
                        let b = columns[d0 + t - level];
                        columns[d0 + t] = (columns[d0 + t] - b * lower[k]) * m;
                    }
                }
            }
        }
        for k in (0..nz - 1).rev() {
            for (n, &i) in xs.iter().enumerate() {
                let (d0, q0) = (k * level + n * run, y0 + ny * i + plane * k);
                for t in 0..run {
                    let up = columns[d0 + t + level];
                    columns[d0 + t] -= up * sweep[q0 + t];
                }
            }
        }
    }
}

/// Transforms every contiguous line of `data` (the plan's length each) in place, with
/// `scratch` grown to what the plan needs.
fn transform(fft: &dyn Fft<f64>, data: &mut [Complex<f64>], scratch: &mut Vec<Complex<f64>>) {
    let need = fft.get_inplace_scratch_len();
    if scratch.len() < need {
        scratch.resize(need, Complex::new(0.0, 0.0));
    }
    fft.process_with_scratch(data, &mut scratch[..need]);
}

/// Moves `data` (this rank's share of `from`) to this rank's share of `to`: one all-to-all in
/// which each pair of ranks sends the values both own, walked in the order `from` stores them
/// (so that the sender reads its storage in sequence); what stays on the rank is copied
/// directly.
#[allow(clippy::too_many_arguments)]
fn redistribute(
    world: &SimpleCommunicator,
    me: usize,
    sent: &std::cell::Cell<usize>,
    from: &Stage,
    to: &Stage,
    data: &[Complex<f64>],
    out: &mut Vec<Complex<f64>>,
    send: &mut Vec<f64>,
    recv: &mut Vec<f64>,
) {
    let ranks = from.0.len();
    let (mine, wanted) = (&from.0[me], &to.0[me]);
    // Every value of `out` is written below: each lies in exactly one rank's share of `from`.
    sized(out, wanted.len());
    for_common(mine, wanted, |a, b, n| out[b..b + n].copy_from_slice(&data[a..a + n]));
    if ranks == 1 {
        return;
    }
    send.clear();
    let mut send_counts = Vec::with_capacity(ranks);
    for s in 0..ranks {
        let before = send.len();
        if s != me {
            for_common(mine, &to.0[s], |a, _, n| data[a..a + n].iter().for_each(|c| send.extend([c.re, c.im])));
        }
        send_counts.push((send.len() - before) as mpi::Count);
    }
    let recv_counts: Vec<mpi::Count> =
        (0..ranks).map(|s| if s == me { 0 } else { 2 * from.0[s].overlap(wanted) as mpi::Count }).collect();
    let displacements = |counts: &[mpi::Count]| {
        counts.iter().scan(0, |at, &c| Some(std::mem::replace(at, *at + c))).collect::<Vec<mpi::Count>>()
    };
    sent.set(sent.get() + send.len() * std::mem::size_of::<f64>());
    let (send_displs, recv_displs) = (displacements(&send_counts), displacements(&recv_counts));
    recv.resize(recv_counts.iter().sum::<mpi::Count>() as usize, 0.0);
    {
        let sent = Partition::new(&send[..], &send_counts[..], &send_displs[..]);
        let mut got = PartitionMut::new(&mut recv[..], &recv_counts[..], &recv_displs[..]);
        world.all_to_all_varcount_into(&sent, &mut got);
    }
    let mut at = 0;
    for s in (0..ranks).filter(|&s| s != me) {
        for_common(&from.0[s], wanted, |_, b, n| {
            for (c, v) in out[b..b + n].iter_mut().zip(recv[at..at + 2 * n].chunks_exact(2)) {
                *c = Complex::new(v[0], v[1]);
            }
            at += 2 * n;
        });
    }
}

/// `v` with `n` values, its storage kept (what it holds is to be overwritten).
fn sized(v: &mut Vec<Complex<f64>>, n: usize) {
    v.resize(n, Complex::new(0.0, 0.0));
}

/// Visits the indices both shares own, in the order `a` stores them (its fastest axis
/// innermost), each axis increasing, as runs `(position in a, position in b, length)`: whole
/// runs along the innermost axis where both store it contiguously, single values elsewhere.
fn for_common(a: &Share, b: &Share, mut visit: impl FnMut(usize, usize, usize)) {
    let common = a.common(b);
    let offsets = |s: &Share, d: usize| common[d].iter().map(|&i| s.offsets()[d][i]).collect::<Vec<_>>();
    let [inner, middle, outer] = a.order;
    let (a0, b0) = (offsets(a, inner), offsets(b, inner));
    let (a1, b1) = (offsets(a, middle), offsets(b, middle));
    let (a2, b2) = (offsets(a, outer), offsets(b, outer));
    let consecutive = |v: &[usize]| v.windows(2).all(|w| w[1] == w[0] + 1);
    let whole = !a0.is_empty() && consecutive(&a0) && consecutive(&b0);
    for (&ao, &bo) in a2.iter().zip(&b2) {
        for (&am, &bm) in a1.iter().zip(&b1) {
            let (am, bm) = (ao + am, bo + bm);
            if whole {
                visit(am + a0[0], bm + b0[0], a0.len());
            } else {
                for (&ai, &bi) in a0.iter().zip(&b0) {
                    visit(am + ai, bm + bi, 1);
                }
            }
        }
    }
}
