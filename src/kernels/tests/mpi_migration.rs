//! Under `mpirun -n N`: after every grain has moved by less than the contact cut-off (some of
//! them across brick faces and the box's seam), the migration leaves each rank owning exactly
//! the grains whose centres lie in its brick, their states to the bit, and holding exactly the
//! contact histories with one of its grains in them, springs to the bit: a contact across a
//! face keeps its spring on both sides. On every process grid `px x py = N` whose bricks are at
//! least the cut-off wide. Exits non-zero, naming the rank and the difference, where they fail.

mod common;

use common::unit;
use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus_kernels::contact::ghosts::{Bricks, GrainState};
use saltus_kernels::contact::migration::{PairHistory, Partner, keep_owned};

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (length, cutoff, radius) = ([1.6e-2, 0.6e-2], 6.0e-4, 2.5e-4);
    let before: Vec<GrainState> = common::scattered(400, length, radius);
    // Each grain moves by up to 0.9 of the cut-off along x and y, wrapped into the box.
    let after: Vec<GrainState> = before
        .iter()
        .map(|g| {
            let mut g = *g;
            for d in 0..2 {
                let step = 0.9 * cutoff * (2.0 * unit(g.id + 7000 + 1000 * d as u64) - 1.0);
                g.position[d] = (g.position[d] + step).rem_euclid(length[d]);
            }
            g
        })
        .collect();
    // Contacts: each grain with the next three ids, and every fifth with the floor (wall 0).
    let mut all = Vec::new();
    for a in 0..400u64 {
        for b in a + 1..(a + 4).min(400) {
            let s = [unit(a * 400 + b), unit(b * 400 + a), unit(a + b + 9000)];
            all.push(PairHistory { a, b: Partner::Grain(b), spring: s.map(|x| 1e-6 * x), damping: unit(a ^ b) });
        }
        if a % 5 == 0 {
            all.push(PairHistory { a, b: Partner::Wall(0), spring: [1e-7 * unit(a), 0.0, 0.0], damping: f64::NAN });
        }
    }
    let (mut wrong, mut checked, mut moved) = (0u64, 0u64, 0u64);
    for px in (1..=size).filter(|p| size % p == 0) {
        let py = size / px;
        let bricks = Bricks { origin: [0.0, 0.0], length, px, py, cells: None };
        if length[0] / (px as f64) < cutoff || length[1] / (py as f64) < cutoff {
            continue;
        }
        let owners = |grains: &[GrainState], r: usize| -> Vec<GrainState> {
            grains.iter().filter(|g| bricks.owner(g.position) == r).copied().collect()
        };
        let mut owned: Vec<GrainState> = owners(&before, rank);
        let mut histories = all.clone();
        keep_owned(&owned, &mut histories);
        // The step: every owned grain to its new place, then the migration.
        for g in owned.iter_mut() {
            *g = after[g.id as usize];
        }
        let left = owned.iter().filter(|g| bricks.owner(g.position) != rank).count() as u64;
        bricks.migrate(&world, rank, &mut owned, &mut histories);
        let want = owners(&after, rank);
        let mut want_histories = all.clone();
        keep_owned(&want, &mut want_histories);
        let same_grains = owned.len() == want.len()
            && owned.iter().zip(&want).all(|(a, b)| {
                a.id == b.id
                    && a.position.map(f64::to_bits) == b.position.map(f64::to_bits)
                    && a.velocity == b.velocity
                    && a.spin == b.spin
            });
        let bits = |h: &PairHistory| (h.a, h.b, h.spring.map(f64::to_bits), h.damping.to_bits());
        let same_histories = histories.len() == want_histories.len()
            && histories.iter().zip(&want_histories).all(|(a, b)| bits(a) == bits(b));
        let here = u64::from(!same_grains) + u64::from(!same_histories);
        if here > 0 {
            eprintln!(
                "{px} x {py}, rank {rank}: {} grains against {}, {} histories against {}",
                owned.len(),
                want.len(),
                histories.len(),
                want_histories.len()
            );
        }
        let (mut total, mut crossed) = (0u64, 0u64);
        world.all_reduce_into(&here, &mut total, SystemOperation::sum());
        world.all_reduce_into(&left, &mut crossed, SystemOperation::sum());
        wrong += total;
        moved += crossed;
        checked += 1;
        if rank == 0 {
            println!("over {px} x {py}: {crossed} grains changed rank, {total} ranks wrong");
        }
    }
    if rank == 0 {
        println!("{size} ranks: {checked} process grids, {moved} grains moved, {wrong} wrong");
    }
    if wrong > 0 || checked == 0 || (size > 1 && moved == 0) {
        std::process::exit(1);
    }
}
