//! The staggered (MAC) grid: pressure at cell centres, each velocity component on the faces
//! normal to it. Uniform and periodic in x and y; in z the cell faces may be stretched, with
//! walls at the first and last face.

/// Cell layout of the channel.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Cells along x, y, z.
    pub n: [usize; 3],
    /// Uniform spacings in x and y [m].
    pub dx: f64,
    pub dy: f64,
    /// Heights of the z faces, from the bottom wall to the top [m] (n_z + 1 values). The bottom
    /// wall is at z = 0 unless the channel stands on a bed's zero plane ([`Grid::channel_above`]).
    pub z_faces: Vec<f64>,
}

impl Grid {
    /// A grid of `n` cells over `lengths` [m], with z faces clustered toward both walls by a
    /// hyperbolic-tangent map of strength `stretch` (0: uniform).
    pub fn channel(n: [usize; 3], lengths: [f64; 3], stretch: f64) -> Self {
        Grid::channel_above(0.0, n, lengths, stretch)
    }

    /// As [`Grid::channel`], with the bottom wall at height `floor` [m] and the top at
    /// `floor + lengths[2]`.
    pub fn channel_above(floor: f64, n: [usize; 3], lengths: [f64; 3], stretch: f64) -> Self {
        let z_faces = (0..=n[2])
            .map(|k| {
                let s = k as f64 / n[2] as f64;
                floor
                    + if stretch == 0.0 {
                        s * lengths[2]
                    } else {
                        0.5 * lengths[2] * (1.0 + (stretch * (2.0 * s - 1.0)).tanh() / stretch.tanh())
                    }
            })
            .collect();
        Grid { n, dx: lengths[0] / n[0] as f64, dy: lengths[1] / n[1] as f64, z_faces }
    }

    /// Height of the bottom wall [m].
    pub fn floor(&self) -> f64 {
        self.z_faces[0]
    }

    /// Height of the top wall [m].
    pub fn top(&self) -> f64 {
        self.z_faces[self.n[2]]
    }

    /// Distance between the walls [m].
    pub fn height(&self) -> f64 {
        self.top() - self.floor()
    }

    /// Height of cell k [m].
    pub fn dz(&self, k: usize) -> f64 {
        self.z_faces[k + 1] - self.z_faces[k]
    }

    /// Height of the centre of cell k [m].
    pub fn z_centre(&self, k: usize) -> f64 {
        0.5 * (self.z_faces[k] + self.z_faces[k + 1])
    }

    /// Distance between the centres of cells k - 1 and k [m] (k in 1..n_z).
    pub fn dz_centres(&self, k: usize) -> f64 {
        self.z_centre(k) - self.z_centre(k - 1)
    }

    /// Index of cell (i, j, k) in a cell-centred array, x fastest.
    pub fn idx(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }

    /// The indices of row (j, k) along x in a cell-centred array (or in a w array, whose levels
    /// are faces): `nx` values, contiguous.
    #[inline]
    pub fn row(&self, j: usize, k: usize) -> std::ops::Range<usize> {
        let start = self.idx(0, j, k);
        start..start + self.n[0]
    }

    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Cells in one horizontal plane.
    pub fn plane(&self) -> usize {
        self.n[0] * self.n[1]
    }

    /// Domain extents along x, y, z [m].
    pub fn lengths(&self) -> [f64; 3] {
        [self.dx * self.n[0] as f64, self.dy * self.n[1] as f64, self.height()]
    }

    /// Cell volume of layer k [m^3].
    pub fn volume(&self, k: usize) -> f64 {
        self.dx * self.dy * self.dz(k)
    }

    /// Height of the smallest cell [m].
    pub fn dz_min(&self) -> f64 {
        (0..self.n[2]).map(|k| self.dz(k)).fold(f64::INFINITY, f64::min)
    }

    /// Periodic neighbour tables along x and y: `next[i] = (i + 1) mod n`, `prev[i] = (i - 1) mod n`.
    pub fn neighbours(&self) -> Neighbours {
        let wrap = |n: usize| ((0..n).map(|i| (i + 1) % n).collect(), (0..n).map(|i| (i + n - 1) % n).collect());
        let (xp, xm) = wrap(self.n[0]);
        let (yp, ym) = wrap(self.n[1]);
        Neighbours { xp, xm, yp, ym }
    }
}

/// Runs `body` for each cell `i` of a row of `nx` cells along x, with `ie` and `iw` its periodic
/// east and west neighbours: `along_x!(nx, |i, ie, iw| { ... })`. The two end cells, which wrap,
/// run on their own; the interior runs as one loop in which `ie = i + 1` and `iw = i - 1`, which
/// the compiler turns into vector instructions when the body reads and writes row slices of
/// length `nx` (their bounds checks then hoist). A macro, not a function taking a closure: the
/// body must be inlined at all three places for that, which a closure called three times is
/// not. Each cell's arithmetic is that of a plain loop, so the results are the same to the bit.
macro_rules! along_x {
    ($nx:expr, |$i:ident, $ie:ident, $iw:ident| $body:block) => {{
        let nx: usize = $nx;
        if nx == 1 {
            let ($i, $ie, $iw) = (0usize, 0usize, 0usize);
            $body
        } else if nx > 1 {
            {
                let ($i, $ie, $iw) = (0usize, 1usize, nx - 1);
                $body
            }
            for $i in 1..nx - 1 {
                let ($ie, $iw) = ($i + 1, $i - 1);
                $body
            }
            {
                let ($i, $ie, $iw) = (nx - 1, 0usize, nx - 2);
                $body
            }
        }
    }};
}
pub(crate) use along_x;

/// Periodic neighbour indices in x and y, so stencil loops need no modulo.
#[derive(Clone, Debug)]
pub struct Neighbours {
    pub xp: Vec<usize>,
    pub xm: Vec<usize>,
    pub yp: Vec<usize>,
    pub ym: Vec<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn along_x_visits_each_cell_once_with_the_periodic_neighbours() {
        for nx in 1..8 {
            let nb = Grid::channel([nx, 3, 2], [1.0, 1.0, 1.0], 0.0).neighbours();
            let mut seen = vec![0usize; nx];
            along_x!(nx, |i, ie, iw| {
                seen[i] += 1;
                assert_eq!((ie, iw), (nb.xp[i], nb.xm[i]), "nx = {nx}, cell {i}");
            });
            assert!(seen.iter().all(|&n| n == 1), "nx = {nx}: {seen:?}");
        }
    }
}
