//! Grains and the flow over MPI ranks: a grain owned by a rank samples the flow on that rank's
//! brick and returns its reaction there, its stencil crossing the brick's faces into the halo
//! where it straddles them; the halo's share is then sent to the ranks whose cells those are
//! and added there ([`HaloBrick::fold`]), so a stencil across a face returns its momentum to
//! both sides, each cell's exactly once.
//!
//! A stencil is built on the whole grid, as one process builds it (the same weights to the
//! bit), then its nodes are placed in the brick's storage ([`on_brick`]). The reactions are
//! summed in order-free sums ([`ExactSum`]), so that the sum a cell receives does not depend on
//! which rank, or in which order, its grains were spread: the same bits on any process grid
//! and in one process summing the same way.

use super::distributed_channel::DistributedChannel;
use super::distributed_halo::HaloBrick;
use super::exact_sum::ExactSum;
use super::grid::Grid;
pub use super::interpolation::spread_exact;
use super::interpolation::{Entry, Kernel, Location, stencil};
use super::sample::{Derived, pore_water, sample_with};
use crate::fluid::FluidSample;
use crate::math::Vec3;
use mpi::point_to_point::send_receive_into_with_tags;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;

/// The stencil `entries` (built on the whole grid `g`) placed in the storage of `brick` (the
/// brick of the stencil location's array: `n_z + 1` levels for w), each node at its
/// periodic image in the brick itself where it has one, else in the halo. `None` where a node
/// lies beyond the halo (the grain is too far outside the brick for this halo).
pub fn on_brick(g: &Grid, brick: &HaloBrick, entries: &[Entry]) -> Option<Vec<Entry>> {
    let [nx, ny, _] = g.n;
    let plane = nx * ny;
    let h = brick.halo as isize;
    let place = |global: usize, start: usize, len: usize, n: usize| -> Option<isize> {
        let d = (global as isize - start as isize).rem_euclid(n as isize);
        if d < len as isize {
            Some(d)
        } else if d >= n as isize - h {
            Some(d - n as isize)
        } else if d < len as isize + h {
            Some(d)
        } else {
            None
        }
    };
    entries
        .iter()
        .map(|e| {
            let (k, rest) = (e.index / plane, e.index % plane);
            let (j, i) = (rest / nx, rest % nx);
            let li = place(i, brick.x.start, brick.x.len(), nx)?;
            let lj = place(j, brick.y.start, brick.y.len(), ny)?;
            Some(Entry { index: brick.at(li, lj, k), ..*e })
        })
        .collect()
}

/// The flow a grain at `x` [m] sees, sampled on this rank's brick of `flow` with its `derived`
/// fields ([`DistributedChannel::derived`]): what [`sample`](super::sample::sample) gives over
/// the whole grid, to the bit. `None` where the stencil reaches beyond the halo.
pub fn sample_on_brick(
    flow: &DistributedChannel,
    derived: &Derived,
    x: Vec3,
    kernel: Kernel,
    rho: f64,
) -> Option<FluidSample> {
    if x.z < flow.grid.floor() {
        return Some(pore_water(derived, rho));
    }
    let placed = |loc: Location| placed_stencil(flow, loc, x, kernel);
    let stencils = [placed(Location::U)?, placed(Location::V)?, placed(Location::W)?, placed(Location::Centre)?];
    Some(sample_with(&stencils, &flow.vel, derived, &flow.walls, rho))
}

/// The stencil at `x` [m] of `kernel` for `loc`, built on the whole grid and placed on this
/// rank's brick of `flow` (the w faces' brick for w); `None` where it reaches beyond the halo.
pub fn placed_stencil(flow: &DistributedChannel, loc: Location, x: Vec3, kernel: Kernel) -> Option<Vec<Entry>> {
    let [cells, faces] = flow.halo_bricks();
    let brick = if loc == Location::W { faces } else { cells };
    on_brick(&flow.grid, brick, &stencil(&flow.grid, loc, x, kernel))
}

impl HaloBrick {
    /// Sends what `field` (this rank's [`Self::dims`] sums) holds in its halo to the ranks whose
    /// cells those are, adds what they send into the brick's own cells, and empties the halo:
    /// the reverse of [`Self::exchange`] (y first, whole rows with their x halos, so that a
    /// corner reaches the diagonal rank through its row's owner; then x). Collective.
    pub fn fold(&self, world: &SimpleCommunicator, field: &mut [ExactSum]) {
        let (h, nx, ny) = (self.halo as isize, self.x.len() as isize, self.y.len() as isize);
        let layers = |from: isize| (from..from + h).collect::<Vec<_>>();
        let all_x: Vec<isize> = (-h..nx + h).collect();
        let rows: Vec<isize> = (0..ny).collect();
        let neighbour = |dx: isize, dy: isize| self.neighbour(dx, dy);
        // (to, from, halo layers sent, own layers they land on at the sender's partner, across, along x)
        let phases = [
            (neighbour(0, -1), neighbour(0, 1), layers(-h), layers(ny - h), all_x.clone(), false),
            (neighbour(0, 1), neighbour(0, -1), layers(ny), layers(0), all_x, false),
            (neighbour(-1, 0), neighbour(1, 0), layers(-h), layers(nx - h), rows.clone(), true),
            (neighbour(1, 0), neighbour(-1, 0), layers(nx), layers(0), rows, true),
        ];
        for (tag, (to, from, sent, onto, across, along_x)) in phases.into_iter().enumerate() {
            let place = |a: isize, b: isize, k: usize| if along_x { self.at(a, b, k) } else { self.at(b, a, k) };
            let mut send = Vec::with_capacity(3 * sent.len() * across.len() * self.levels);
            for k in 0..self.levels {
                for &b in &across {
                    for &a in &sent {
                        let cell = &mut field[place(a, b, k)];
                        send.extend(cell.to_words());
                        *cell = ExactSum::default();
                    }
                }
            }
            let mut recv = vec![0u64; send.len()];
            send_receive_into_with_tags(
                &send[..],
                &world.process_at_rank(to as i32),
                16 + tag as i32,
                &mut recv[..],
                &world.process_at_rank(from as i32),
                16 + tag as i32,
            );
            let mut words = recv.chunks_exact(3);
            for k in 0..self.levels {
                for &b in &across {
                    for &a in &onto {
                        let w = words.next().expect("as many sums as were sent");
                        field[place(a, b, k)].merge(ExactSum::from_words([w[0], w[1], w[2]]));
                    }
                }
            }
        }
    }
}
