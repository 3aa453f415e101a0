//! The halo exchange of the LES's fields over MPI ranks: each rank holds a brick of a field
//! (the planner's bricks, [`super::pencils::Pencils::brick`]) with `halo` layers of its
//! neighbours' cells around it in x and y, periodic, every level. The stencils of advection,
//! stress and the closure read those layers. Two phases, x then y, the second sending whole
//! rows with their x halos, so that the corners come from the diagonal neighbours without a
//! message of their own. Values are copied, never combined: the halos equal the neighbours'
//! cells to the bit.

use super::pencils::split;
use mpi::point_to_point::send_receive_into_with_tags;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::ops::Range;

/// One rank's brick of an `n_x x n_y` grid of `levels` levels, with its halo.
#[derive(Clone, Debug)]
pub struct HaloBrick {
    pub px: usize,
    pub py: usize,
    pub rank: usize,
    /// Cells of the brick along x and y (global indices).
    pub x: Range<usize>,
    pub y: Range<usize>,
    pub halo: usize,
    pub levels: usize,
    /// Cells of the whole grid along x and y.
    pub n: [usize; 2],
}

impl HaloBrick {
    /// The brick of `rank` over `px x py` ranks; refused where a brick along a cut direction
    /// would be narrower than its halo (its neighbour's layers would reach past it).
    pub fn new(n: [usize; 2], px: usize, py: usize, rank: usize, halo: usize, levels: usize) -> Result<Self, String> {
        for (cells, parts, axis) in [(n[0], px, "x"), (n[1], py, "y")] {
            if parts == 0 || cells / parts < halo {
                return Err(format!(
                    "{cells} cells along {axis} over {parts} ranks: each brick needs at least {halo} (its halo)"
                ));
            }
        }
        let (rx, ry) = (rank % px, rank / px);
        Ok(HaloBrick { px, py, rank, x: split(n[0], px, rx), y: split(n[1], py, ry), halo, levels, n })
    }

    /// Stored values along x, y and z: the brick and its halo on both sides in x and y.
    pub fn dims(&self) -> [usize; 3] {
        [self.x.len() + 2 * self.halo, self.y.len() + 2 * self.halo, self.levels]
    }

    /// Storage place of the brick's cell `(i, j)` of level `k`, `i` and `j` counted from the
    /// brick's first cell (`-halo` to `len + halo - 1`), x fastest.
    pub fn at(&self, i: isize, j: isize, k: usize) -> usize {
        let [sx, sy, _] = self.dims();
        let h = self.halo as isize;
        (i + h) as usize + sx * ((j + h) as usize + sy * k)
    }

    /// The rank `(dx, dy)` bricks away, periodic.
    pub(super) fn neighbour(&self, dx: isize, dy: isize) -> usize {
        let (px, py) = (self.px as isize, self.py as isize);
        let (rx, ry) = ((self.rank % self.px) as isize, (self.rank / self.px) as isize);
        ((rx + dx).rem_euclid(px) + px * (ry + dy).rem_euclid(py)) as usize
    }

    /// This brick's share of a whole field of `g` (levels as [`Self::levels`]), its halo
    /// included (periodic in x and y), laid out as [`Self::dims`].
    pub fn from_whole(&self, g: &super::grid::Grid, whole: &[f64]) -> Vec<f64> {
        let [nx, ny, _] = g.n;
        let [sx, sy, _] = self.dims();
        let h = self.halo as isize;
        let mut out = vec![0.0; sx * sy * self.levels];
        for k in 0..self.levels {
            for j in -h..self.y.len() as isize + h {
                for i in -h..self.x.len() as isize + h {
                    let gi = (self.x.start as isize + i).rem_euclid(nx as isize) as usize;
                    let gj = (self.y.start as isize + j).rem_euclid(ny as isize) as usize;
                    out[self.at(i, j, k)] = whole[gi + nx * (gj + ny * k)];
                }
            }
        }
        out
    }

    /// Appends the brick's own values of `field` (no halo), level by level, rows in y, x fastest.
    pub fn interior_into(&self, field: &[f64], out: &mut Vec<f64>) {
        let nx = self.x.len();
        for k in 0..self.levels {
            for j in 0..self.y.len() {
                let start = self.at(0, j as isize, k);
                out.extend_from_slice(&field[start..start + nx]);
            }
        }
    }

    /// Writes the values of [`Self::interior_into`], taken from `values`, into their cells of a
    /// whole field of an `n` grid.
    pub fn interior_from(&self, n: [usize; 3], values: &mut impl Iterator<Item = f64>, whole: &mut [f64]) {
        let [nx, ny, _] = n;
        for k in 0..self.levels {
            for j in self.y.clone() {
                for i in self.x.clone() {
                    whole[i + nx * (j + ny * k)] = values.next().expect("a value for every cell of the brick");
                }
            }
        }
    }

    /// The brick of rank `rank` of the same process grid, halo and levels.
    pub fn moved_to(&self, rank: usize) -> HaloBrick {
        let (rx, ry) = (rank % self.px, rank / self.px);
        let n = self.n;
        HaloBrick { rank, x: split(n[0], self.px, rx), y: split(n[1], self.py, ry), ..self.clone() }
    }

    /// Fills the halo of `field` (this rank's [`Self::dims`] values) from the neighbours' bricks.
    /// Collective: every rank of `world` calls it.
    pub fn exchange(&self, world: &SimpleCommunicator, field: &mut [f64]) {
        self.exchange_layers(world, field, self.halo);
    }

    /// As [`Self::exchange`], the innermost `layers` of the halo only (at most [`Self::halo`]):
    /// what a stencil of that reach reads; the layers beyond keep what they held.
    pub fn exchange_layers(&self, world: &SimpleCommunicator, field: &mut [f64], layers: usize) {
        let (h, nx, ny) = (layers.min(self.halo) as isize, self.x.len() as isize, self.y.len() as isize);
        // Along x: the brick's rows; along y: whole rows with their x halos.
        let layers = |from: isize| (from..from + h).collect::<Vec<_>>();
        let all_x: Vec<isize> = (-h..nx + h).collect();
        let rows: Vec<isize> = (0..ny).collect();
        let phases = [
            // (to, from, columns sent, columns received, rows), toward +x then -x.
            (self.neighbour(1, 0), self.neighbour(-1, 0), layers(nx - h), layers(-h), rows.clone(), true),
            (self.neighbour(-1, 0), self.neighbour(1, 0), layers(0), layers(nx), rows, true),
            (self.neighbour(0, 1), self.neighbour(0, -1), layers(ny - h), layers(-h), all_x.clone(), false),
            (self.neighbour(0, -1), self.neighbour(0, 1), layers(0), layers(ny), all_x, false),
        ];
        for (tag, (to, from, sent, got, across, along_x)) in phases.into_iter().enumerate() {
            let place = |a: isize, b: isize, k: usize| if along_x { self.at(a, b, k) } else { self.at(b, a, k) };
            let mut send = Vec::with_capacity(sent.len() * across.len() * self.levels);
            for k in 0..self.levels {
                for &b in &across {
                    for &a in &sent {
                        send.push(field[place(a, b, k)]);
                    }
                }
            }
            let mut recv = vec![0.0; send.len()];
            send_receive_into_with_tags(
                &send[..],
                &world.process_at_rank(to as i32),
                tag as i32,
                &mut recv[..],
                &world.process_at_rank(from as i32),
                tag as i32,
            );
            let mut values = recv.into_iter();
            for k in 0..self.levels {
                for &b in &across {
                    for &a in &got {
                        field[place(a, b, k)] = values.next().expect("as many values as were sent");
                    }
                }
            }
        }
    }
}
