//! Grains changing rank over MPI: after a step, a grain whose centre has left its rank's brick
//! goes to the rank that now holds it, and the histories of its contacts (tangential spring,
//! the wet damping fixed at first touch) go with it, so that a contact across a brick face keeps
//! its spring. A pair of grains on two ranks is a contact on both (each rank works out the force
//! on its own grain, from the same numbers, so both copies of its history stay equal to the bit);
//! a rank keeps a history while it owns one of the pair's grains. Two phases, x then y, as the
//! ghosts ([`super::ghosts`]): a grain moves at most one brick along each axis in a step (a brick
//! is at least the contact cut-off across, which no grain crosses in one step), so a move to a
//! diagonal brick passes through the x neighbour. Positions are not shifted: the caller keeps
//! them wrapped into the box.

use super::ghosts::GrainState;
#[cfg(feature = "mpi")]
use super::ghosts::{Bricks, WIRE};
#[cfg(feature = "mpi")]
use mpi::{point_to_point::send_receive_into_with_tags, topology::SimpleCommunicator, traits::*};
use std::collections::HashSet;

/// The other side of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Partner {
    Grain(u64),
    Wall(u32),
}

/// A contact's history: grain `a` (the lower id of two grains) against `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairHistory {
    pub a: u64,
    pub b: Partner,
    /// Accumulated tangential displacement [m].
    pub spring: [f64; 3],
    /// Damping ratio fixed at first touch [-] (NaN: the law's own).
    pub damping: f64,
}

impl PairHistory {
    /// The pair's key, the same on every rank.
    pub fn key(&self) -> (u64, Partner) {
        (self.a, self.b)
    }

    /// Whether one of the pair's grains is in `ids`.
    pub fn involves_any(&self, ids: &HashSet<u64>) -> bool {
        ids.contains(&self.a) || matches!(self.b, Partner::Grain(b) if ids.contains(&b))
    }
}

/// Values of one history on the wire: a, b (a wall as -1 - its index), spring, damping.
pub const HISTORY_WIRE: usize = 6;

impl PairHistory {
    /// Appends the history's wire values to `out`.
    pub fn write(&self, out: &mut Vec<f64>) {
        out.push(self.a as f64);
        out.push(match self.b {
            Partner::Grain(id) => id as f64,
            Partner::Wall(w) => -1.0 - w as f64,
        });
        out.extend(self.spring);
        out.push(self.damping);
    }

    /// The history of its wire values.
    pub fn read(v: &[f64]) -> Self {
        let b = if v[1] < 0.0 { Partner::Wall((-1.0 - v[1]) as u32) } else { Partner::Grain(v[1] as u64) };
        PairHistory { a: v[0] as u64, b, spring: [v[2], v[3], v[4]], damping: v[5] }
    }
}

/// Keeps the histories with a grain of `owned` in them, each key once (the first met), in key
/// order: a rank's histories after a migration.
pub fn keep_owned(owned: &[GrainState], histories: &mut Vec<PairHistory>) {
    let ids: HashSet<u64> = owned.iter().map(|g| g.id).collect();
    histories.retain(|h| h.involves_any(&ids));
    // A stable sort keeps the first of equal keys first; the copies are equal anyway.
    histories.sort_by_key(PairHistory::key);
    histories.dedup_by(|later, first| later.key() == first.key());
}

#[cfg(feature = "mpi")]
impl Bricks {
    /// Moves the grains of `owned` that have left `rank`'s brick to the ranks now holding them,
    /// with their contacts' histories, and takes in those that arrive; `histories` ends as
    /// [`keep_owned`] leaves it. Collective: every rank calls it. Panics where a grain has moved
    /// further than the next brick (a step longer than the contact cut-off allows).
    pub fn migrate(
        &self,
        world: &SimpleCommunicator,
        rank: usize,
        owned: &mut Vec<GrainState>,
        histories: &mut Vec<PairHistory>,
    ) {
        let (rx, ry) = (rank % self.px, rank / self.px);
        let parts = [self.px, self.py];
        let brick_along = |d: usize, x: f64| (0..parts[d]).find(|&n| x < self.faces(d, n)[1]).unwrap_or(parts[d] - 1);
        for d in 0..2 {
            let here = [rx, ry][d];
            let n = parts[d] as isize;
            let neighbour = |s: isize| {
                let (mut x, mut y) = (rx as isize, ry as isize);
                if d == 0 {
                    x = (x + s).rem_euclid(n)
                } else {
                    y = (y + s).rem_euclid(n)
                }
                (x + self.px as isize * y) as usize
            };
            // Which way each leaving grain goes: +1 or -1 brick along d, periodic.
            let direction = |g: &GrainState| -> isize {
                let there = brick_along(d, g.position[d]) as isize;
                let step = (there - here as isize).rem_euclid(n);
                match step {
                    0 => 0,
                    1 => 1,
                    s if s == n - 1 => -1,
                    _ => panic!("grain {} moved {step} bricks along axis {d} in one step", g.id),
                }
            };
            for (tag, s) in [1isize, -1].into_iter().enumerate() {
                if parts[d] == 1 {
                    break;
                }
                // With two bricks along d both neighbours are the other rank: every leaving grain
                // goes in the first pass.
                let (leaving, staying): (Vec<GrainState>, Vec<GrainState>) =
                    owned.iter().partition(|g| direction(g) == s);
                *owned = staying;
                let mut send = vec![leaving.len() as f64];
                for g in &leaving {
                    g.write(&mut send);
                }
                let ids: HashSet<u64> = leaving.iter().map(|g| g.id).collect();
                for h in histories.iter().filter(|h| h.involves_any(&ids)) {
                    h.write(&mut send);
                }
                let (to, from) = (neighbour(s), neighbour(-s));
                let mut count = [0u64];
                let base = (8 * d + 2 * tag) as i32;
                send_receive_into_with_tags(
                    &[send.len() as u64][..],
                    &world.process_at_rank(to as i32),
                    base,
                    &mut count[..],
                    &world.process_at_rank(from as i32),
                    base,
                );
                let mut recv = vec![0.0; count[0] as usize];
                send_receive_into_with_tags(
                    &send[..],
                    &world.process_at_rank(to as i32),
                    base + 1,
                    &mut recv[..],
                    &world.process_at_rank(from as i32),
                    base + 1,
                );
                let grains = recv[0] as usize;
                let (g_part, h_part) = recv[1..].split_at(grains * WIRE);
                owned.extend(g_part.chunks_exact(WIRE).map(GrainState::read));
                histories.extend(h_part.chunks_exact(HISTORY_WIRE).map(PairHistory::read));
            }
        }
        owned.sort_by_key(|g| g.id);
        keep_owned(owned, histories);
    }
}
