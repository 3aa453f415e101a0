//! Where the data of the distributed Poisson solve lie at each of its stages: a pure layout of
//! the grid over a `px x py` process grid, used by the MPI solver
//! (`distributed_poisson`, feature `mpi`) and by the planner of `saltus check --ranks`, which
//! counts from it the bytes each rank sends.
//!
//! Each rank `rx + px ry` starts with a column brick (a range of x and of y, every level). The
//! solve goes to x pencils for the transforms in x, to y pencils for those in y, to z pencils
//! for the wall-normal sweeps, and back (the 2D-decomposition approach of 2DECOMP&FFT and
//! CaNS). Two real levels travel as one complex plane, as in the serial solver, so the x and y
//! pencils split level pairs; the y pencils hold whole classes `{i, n_x - i}` of x wavenumbers,
//! so that the Hermitian unpacking finds each mode's mirror on its own rank.

use std::ops::Range;

/// Bytes of one complex value.
pub const COMPLEX_BYTES: usize = 16;

/// Halo layers of the distributed LES step (`distributed_channel`): its stencils reach one cell.
pub const FLOW_HALO: usize = 1;

/// Halo exchanges of one distributed LES step, of fields at the cell levels (u, v before the
/// closure, before the second and third substages and before each projection: 12; the eddy
/// viscosity once; the pressure after each solve: 3) and of w on the z faces (6). The distributed
/// step counts its own and its test holds it to these.
pub const HALO_EXCHANGES_PER_STEP: [usize; 2] = [16, 6];

/// Halo exchanges, of the whole halo, by which a coupled flow refreshes what its grains sample
/// once per fluid step (`DistributedChannel::derived`): at the cell levels u, v, the pressure
/// gradient's and the stress divergence's u and v, the vorticity's three components (9); on
/// the z faces w and the two fields' w (3). The step's own exchanges refresh one layer.
pub const COUPLING_EXCHANGES_PER_FLUID_STEP: [usize; 2] = [9, 3];

/// Halo exchanges, of the first layer, that the grains' subgrid wakes add once per fluid step
/// (`DistributedChannel::share_source`): the source's u and v, whose east and north faces a
/// cell's wake work reads (at the cell levels).
pub const WAKE_EXCHANGES_PER_FLUID_STEP: [usize; 2] = [2, 0];

/// The share `p` of `n` items split as evenly as possible into `parts` contiguous ranges.
pub fn split(n: usize, parts: usize, p: usize) -> Range<usize> {
    n * p / parts..n * (p + 1) / parts
}

/// What one rank holds at one stage: the sorted indices it owns along each axis (x, y, and z
/// or level pair), and where each lies in its storage.
#[derive(Clone, Debug)]
pub struct Share {
    pub axes: [Vec<usize>; 3],
    /// Storage offset of each global index along each axis (its position there times the
    /// axis's stride; `usize::MAX`: not owned): an index's place is the sum of its three.
    offset: [Vec<usize>; 3],
    /// The axes from the fastest stored to the slowest.
    pub order: [usize; 3],
}

impl Share {
    /// The share owning `axes` of an index space of `extent`, stored with the axes in `order`
    /// (fastest first).
    pub fn new(axes: [Vec<usize>; 3], extent: [usize; 3], order: [usize; 3]) -> Self {
        let mut stride = [0; 3];
        let mut s = 1;
        for &d in &order {
            stride[d] = s;
            s *= axes[d].len();
        }
        let offset = std::array::from_fn(|d| {
            let mut p = vec![usize::MAX; extent[d]];
            for (n, &i) in axes[d].iter().enumerate() {
                p[i] = n * stride[d];
            }
            p
        });
        Share { axes, offset, order }
    }

    /// Values held.
    pub fn len(&self) -> usize {
        self.axes.iter().map(Vec::len).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Storage position of the owned index `(i, j, k)`.
    pub fn at(&self, i: usize, j: usize, k: usize) -> usize {
        self.offset[0][i] + self.offset[1][j] + self.offset[2][k]
    }

    /// The storage offsets along each axis ([`Self::at`] is their sum).
    pub fn offsets(&self) -> &[Vec<usize>; 3] {
        &self.offset
    }

    /// The indices both shares own along each axis, in increasing order.
    pub fn common(&self, other: &Share) -> [Vec<usize>; 3] {
        std::array::from_fn(|d| self.axes[d].iter().copied().filter(|&i| other.offset[d][i] != usize::MAX).collect())
    }

    /// How many values both shares own.
    pub fn overlap(&self, other: &Share) -> usize {
        self.common(other).iter().map(Vec::len).product()
    }
}

/// One stage's shares, one per rank.
#[derive(Clone, Debug)]
pub struct Stage(pub Vec<Share>);

impl Stage {
    /// Values that `rank` sends to other ranks when the data go from this stage to `to`.
    pub fn sent(&self, to: &Stage, rank: usize) -> usize {
        (0..self.0.len()).filter(|&s| s != rank).map(|s| self.0[rank].overlap(&to.0[s])).sum()
    }
}

/// The stages of one solve of a grid of `n` cells over `px x py` ranks.
#[derive(Clone, Debug)]
pub struct Pencils {
    pub n: [usize; 3],
    pub px: usize,
    pub py: usize,
    /// Column bricks with every level (the caller's layout), x fastest, then y, then z.
    pub levels: Stage,
    /// The same bricks as level pairs.
    pub pairs: Stage,
    /// Whole x rows of some y and level pairs, x fastest.
    pub x_pencils: Stage,
    /// Whole y rows of some x wavenumber classes and level pairs, y fastest; and the same
    /// wavenumbers unpacked into their levels.
    pub y_pairs: Stage,
    pub y_levels: Stage,
    /// Whole z columns of some wavenumber pairs, stored a level at a time, y fastest.
    pub z_pencils: Stage,
}

impl Pencils {
    /// Whether every rank would own something at every stage of a grid of `n` cells over
    /// `px x py` ranks; the error names the limit.
    pub fn check(n: [usize; 3], px: usize, py: usize) -> Result<(), String> {
        let [nx, ny, nz] = n;
        let pairs = nz.div_ceil(2);
        let classes = nx / 2 + 1;
        let limits = [
            (nx, px, "x cells over the ranks along x"),
            (ny, py, "y cells over the ranks along y"),
            (ny, px, "y cells over the ranks along x (the x pencils)"),
            (classes, px, "x wavenumber pairs n_x / 2 + 1 over the ranks along x (the y pencils)"),
            (pairs, py, "level pairs ceil(n_z / 2) over the ranks along y (the x and y pencils)"),
        ];
        for (count, p, what) in limits {
            if p == 0 || count < p {
                return Err(format!("{px} x {py} ranks: {count} {what} leave a pencil empty"));
            }
        }
        Ok(())
    }

    /// The layout, or an error naming the limit a pencil would break (every rank must own
    /// something at every stage).
    pub fn new(n: [usize; 3], px: usize, py: usize) -> Result<Self, String> {
        Self::check(n, px, py)?;
        let [nx, ny, nz] = n;
        let pairs = nz.div_ceil(2);
        let classes = nx / 2 + 1;
        let all = |n: usize| (0..n).collect::<Vec<_>>();
        let range = |r: Range<usize>| r.collect::<Vec<_>>();
        let mirrored = |rx: usize| {
            let mut v: Vec<usize> = split(classes, px, rx).flat_map(|c| [c, (nx - c) % nx]).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let stage = |f: &dyn Fn(usize, usize) -> Share| Stage((0..px * py).map(|r| f(r % px, r / px)).collect());
        let (cells, paired) = ([nx, ny, nz], [nx, ny, pairs]);
        let levels_of = |m: Range<usize>| (2 * m.start..(2 * m.end).min(nz)).collect::<Vec<_>>();
        Ok(Pencils {
            n,
            px,
            py,
            levels: stage(&|rx, ry| {
                Share::new([range(split(nx, px, rx)), range(split(ny, py, ry)), all(nz)], cells, [0, 1, 2])
            }),
            pairs: stage(&|rx, ry| {
                Share::new([range(split(nx, px, rx)), range(split(ny, py, ry)), all(pairs)], paired, [0, 1, 2])
            }),
            x_pencils: stage(&|rx, ry| {
                Share::new([all(nx), range(split(ny, px, rx)), range(split(pairs, py, ry))], paired, [0, 1, 2])
            }),
            y_pairs: stage(&|rx, ry| {
                Share::new([mirrored(rx), all(ny), range(split(pairs, py, ry))], paired, [1, 0, 2])
            }),
            y_levels: stage(&|rx, ry| {
                Share::new([mirrored(rx), all(ny), levels_of(split(pairs, py, ry))], cells, [1, 0, 2])
            }),
            z_pencils: stage(&|rx, ry| Share::new([mirrored(rx), range(split(ny, py, ry)), all(nz)], cells, [1, 0, 2])),
        })
    }

    /// The x and y cell ranges of `rank`'s columns.
    pub fn brick(&self, rank: usize) -> [Range<usize>; 2] {
        [split(self.n[0], self.px, rank % self.px), split(self.n[1], self.py, rank / self.px)]
    }

    /// Messages `rank` sends in one solve: one to each other rank it shares values with, at each
    /// redistribution, and one for the volume mean's reduction.
    pub fn messages_per_solve(&self, rank: usize) -> usize {
        if self.px * self.py < 2 {
            return 0;
        }
        let ranks = self.px * self.py;
        let to_others = |(from, to): &(&Stage, &Stage)| {
            (0..ranks).filter(|&s| s != rank && from.0[rank].overlap(&to.0[s]) > 0).count()
        };
        self.moves().iter().map(to_others).sum::<usize>() + 1
    }

    /// The solve's six redistributions in order, each from one stage to the next.
    pub fn moves(&self) -> [(&Stage, &Stage); 6] {
        [
            (&self.pairs, &self.x_pencils),
            (&self.x_pencils, &self.y_pairs),
            (&self.y_levels, &self.z_pencils),
            (&self.z_pencils, &self.y_levels),
            (&self.y_pairs, &self.x_pencils),
            (&self.x_pencils, &self.pairs),
        ]
    }

    /// Bytes `rank` sends to the other ranks in one solve: the six redistributions of complex
    /// values (columns to x, y and z pencils and back), and its part of the volume mean's
    /// reduction (one f64 per x row and level, `n_y n_z`, sent once to each other rank at most).
    pub fn bytes_per_solve(&self, rank: usize) -> usize {
        if self.px * self.py < 2 {
            return 0;
        }
        // What does not stay on the rank goes to the others.
        let values: usize =
            self.moves().iter().map(|(from, to)| from.0[rank].len() - from.0[rank].overlap(&to.0[rank])).sum();
        values * COMPLEX_BYTES + self.n[1] * self.n[2] * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_gives_each_index_to_exactly_one_rank_on_every_process_grid() {
        let n: [usize; 3] = [12, 10, 9];
        let [nx, ny, nz] = n;
        let pairs = nz.div_ceil(2);
        for (px, py) in [(1, 1), (2, 1), (1, 2), (2, 2), (3, 2), (7, 1), (1, 5)] {
            let d = Pencils::new(n, px, py).unwrap();
            let stages = [
                (&d.levels, nz),
                (&d.pairs, pairs),
                (&d.x_pencils, pairs),
                (&d.y_pairs, pairs),
                (&d.y_levels, nz),
                (&d.z_pencils, nz),
            ];
            for (s, (Stage(shares), third)) in stages.into_iter().enumerate() {
                let mut owners = vec![0usize; nx * ny * third];
                for sh in shares.iter() {
                    let mut seen = vec![false; sh.len()];
                    for &k in &sh.axes[2] {
                        for &j in &sh.axes[1] {
                            for &i in &sh.axes[0] {
                                owners[i + nx * (j + ny * k)] += 1;
                                // Each owned index has a storage place of its own.
                                assert!(!std::mem::replace(&mut seen[sh.at(i, j, k)], true));
                            }
                        }
                    }
                }
                assert!(owners.iter().all(|&o| o == 1), "{px} x {py}, stage {s}: {owners:?}");
            }
            for sh in &d.y_pairs.0 {
                let xs = &sh.axes[0];
                assert!(xs.iter().all(|&i| xs.contains(&((nx - i) % nx))), "{px} x {py}: {xs:?}");
            }
        }
    }

    #[test]
    fn a_process_grid_that_would_empty_a_pencil_is_refused_naming_the_limit() {
        // 12 x cells make 7 wavenumber classes: 8 ranks along x leave one without.
        let e = Pencils::new([12, 10, 9], 8, 1).err().expect("refused");
        assert!(e.contains("wavenumber pairs"), "{e}");
        // 9 levels make 5 pairs: 6 ranks along y leave one without.
        let e = Pencils::new([12, 10, 9], 1, 6).err().expect("refused");
        assert!(e.contains("level pairs"), "{e}");
        assert!(Pencils::new([12, 10, 9], 7, 1).is_ok());
    }

    #[test]
    fn each_move_keeps_or_sends_every_value_once_and_one_rank_sends_nothing() {
        let n = [16, 8, 12];
        assert_eq!(Pencils::new(n, 1, 1).unwrap().bytes_per_solve(0), 0);
        for (px, py) in [(2, 1), (1, 2), (2, 2), (4, 1)] {
            let p = Pencils::new(n, px, py).unwrap();
            let moves = [(&p.pairs, &p.x_pencils), (&p.x_pencils, &p.y_pairs), (&p.y_levels, &p.z_pencils)];
            for (from, to) in moves {
                let total: usize = from.0.iter().map(Share::len).sum();
                let kept: usize = (0..px * py).map(|r| from.0[r].overlap(&to.0[r])).sum();
                let sent: usize = (0..px * py).map(|r| from.sent(to, r)).sum();
                assert_eq!(kept + sent, total, "{px} x {py}");
            }
        }
        // 2 x 1, columns to x pencils: rank 0 holds x 0..8, every y, 6 pairs; rank 1's x pencil
        // takes y 4..8 of every x and pair, so 8 x 4 x 6 values go across.
        let p = Pencils::new(n, 2, 1).unwrap();
        assert_eq!(p.pairs.sent(&p.x_pencils, 0), 8 * 4 * 6);
        // 64^3 over 2 x 1, rank 0: half its 32 x 64 x 32 pairs to and from the x pencils (32768
        // each way); the x pencils hold 65536, of which the 31 wavenumbers of classes 0..16
        // (0..16 and 49..64) stay: 33792 out, and of the y pencils' 31 x 64 x 32, 31744 back; the
        // z pencils split x as the y pencils do, so nothing moves there. 131072 complex values
        // and the mean's 64 x 64 row sums.
        let p = Pencils::new([64, 64, 64], 2, 1).unwrap();
        assert_eq!(p.bytes_per_solve(0), 131072 * COMPLEX_BYTES + 64 * 64 * 8);
        // Four of the six moves cross between the two ranks (the z pencils split x as the y
        // pencils do), and the reduction.
        assert_eq!(p.messages_per_solve(0), 5);
        // 8 x 4: rank 0 holds y 0..16; the x pencils of rx = 0 and 1 (y 0..8, 8..16, each over
        // the 4 pair ranges) meet it, so its first move reaches 7 ranks, not all 31.
        let p = Pencils::new([64, 64, 64], 8, 4).unwrap();
        let first = (1..32).filter(|&s| p.pairs.0[0].overlap(&p.x_pencils.0[s]) > 0).count();
        assert_eq!(first, 7);
        for (px, py) in [(2, 1), (1, 2), (2, 2), (4, 1)] {
            let p = Pencils::new(n, px, py).unwrap();
            for r in 0..px * py {
                let sent: usize = p.moves().iter().map(|(from, to)| from.sent(to, r)).sum();
                assert_eq!(p.bytes_per_solve(r), sent * COMPLEX_BYTES + n[1] * n[2] * 8, "{px} x {py}, rank {r}");
            }
        }
    }
}
