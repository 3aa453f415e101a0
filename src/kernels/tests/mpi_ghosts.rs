//! Under `mpirun -n N`: each rank's ghost grains are exactly the grains and periodic images
//! whose centres lie within the cut-off outside its brick (found by brute force over every
//! grain and image), their states equal to the bit, on every process grid `px x py = N` whose
//! bricks are at least the cut-off wide; a plan of the exchange, replayed after every grain
//! moved, brings the same ghosts with their new states. Exits non-zero, naming the rank and the difference,
//! where they are not.

mod common;

use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus_kernels::contact::ghosts::{Bricks, GrainState, Images};

fn key(g: &GrainState) -> (u64, u64, u64) {
    (g.id, g.position[0].to_bits(), g.position[1].to_bits())
}

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (length, cutoff, radius) = ([1.6e-2, 0.6e-2], 6.0e-4, 2.5e-4);
    let grains: Vec<GrainState> = common::scattered(400, length, radius);
    let (mut wrong, mut checked) = (0u64, 0u64);
    for px in (1..=size).filter(|p| size % p == 0) {
        let py = size / px;
        let bricks = Bricks { origin: [0.0, 0.0], length, px, py, cells: None };
        if length[0] / (px as f64) < cutoff || length[1] / (py as f64) < cutoff {
            continue;
        }
        let owned: Vec<GrainState> = grains.iter().filter(|g| bricks.owner(g.position) == rank).copied().collect();
        let mut got = bricks.ghosts(&world, rank, &owned, cutoff, Images::Shifted);
        // Brute force: every grain's nine images whose centre lies in the brick grown by the
        // cut-off but not in the brick itself.
        let ([xlo, xhi], [ylo, yhi]) = (bricks.faces(0, rank % px), bricks.faces(1, rank / px));
        let mut want = Vec::new();
        for g in &grains {
            for sx in [-length[0], 0.0, length[0]] {
                for sy in [-length[1], 0.0, length[1]] {
                    let mut image = *g;
                    if sx != 0.0 {
                        image.position[0] += sx;
                    }
                    if sy != 0.0 {
                        image.position[1] += sy;
                    }
                    let [x, y, _] = image.position;
                    let near = x >= xlo - cutoff && x < xhi + cutoff && y >= ylo - cutoff && y < yhi + cutoff;
                    let inside = x >= xlo && x < xhi && y >= ylo && y < yhi;
                    if near && !inside {
                        want.push(image);
                    }
                }
            }
        }
        got.sort_by_key(key);
        want.sort_by_key(key);
        // In the box: the same grains, each once at its own centre, none of this rank's own,
        // where an axis has more than one brick (with one, the nearest image finds them).
        let in_box = bricks.ghosts(&world, rank, &owned, cutoff, Images::InBox);
        let mut want_in_box: Vec<GrainState> = want
            .iter()
            .filter_map(|w| grains.iter().find(|g| g.id == w.id).copied())
            .filter(|g| bricks.owner(g.position) != rank)
            .filter(|g| {
                // Reached through an axis of more than one brick: not an image of this rank's own
                // brick along an axis it spans alone.
                let shifted = want.iter().filter(|w| w.id == g.id);
                shifted
                    .clone()
                    .any(|w| (px > 1 || w.position[0] == g.position[0]) && (py > 1 || w.position[1] == g.position[1]))
            })
            .collect();
        want_in_box.sort_by_key(|g| g.id);
        want_in_box.dedup_by_key(|g| g.id);
        // The plan sends the same grains again with their new states: every grain moved and
        // sped up (as a step between the contact list's builds would), the replay gives the
        // planned ghosts, each with its grain's new state to the bit.
        let (planned, plan) = bricks.planned_ghosts(&world, rank, &owned, cutoff, Images::InBox);
        let moved = |g: &GrainState| {
            let mut g = *g;
            g.position[0] += 1.0e-5 * (g.id % 7) as f64;
            g.velocity[2] -= 0.01;
            g
        };
        let sent: Vec<GrainState> =
            plan.owned.iter().map(|id| moved(owned.iter().find(|g| g.id == *id).expect("an owned grain"))).collect();
        let replayed = bricks.replay_ghosts(&world, rank, &sent, &plan);
        let replay_right = planned == in_box
            && replayed.len() == planned.len()
            && replayed.iter().zip(&planned).all(|(r, p)| *r == moved(p));
        if !replay_right {
            eprintln!("{px} x {py}, rank {rank}: the replayed plan's ghosts differ from the grains it planned, moved");
        }
        let here = u64::from(got != want || in_box != want_in_box || !replay_right);
        if here > 0 {
            let missing = want.iter().filter(|w| !got.contains(w)).count();
            let extra = got.iter().filter(|g| !want.contains(g)).count();
            eprintln!(
                "{px} x {py}, rank {rank}: {} ghosts against {} expected ({missing} missing, {extra} extra)",
                got.len(),
                want.len()
            );
        }
        let mut total = 0u64;
        world.all_reduce_into(&here, &mut total, SystemOperation::sum());
        wrong += total;
        checked += 1;
        if rank == 0 {
            println!("{px} x {py}: {} ghosts on rank 0, {total} ranks wrong", got.len());
        }
    }
    if rank == 0 {
        println!("{size} ranks: {checked} process grids, {wrong} ranks with wrong ghosts");
    }
    if wrong > 0 || checked == 0 {
        std::process::exit(1);
    }
}
