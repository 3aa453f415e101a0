//! What the multi-rank tests share: a deterministic scatter of grains, and the verdict over
//! the ranks. Each test binary uses a part of it.
#![allow(dead_code)]

use mpi::collective::SystemOperation;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use saltus_kernels::contact::ghosts::GrainState;

/// The sum over every rank of this rank's count of wrong values. Collective.
pub fn summed(world: &SimpleCommunicator, here: u64) -> u64 {
    let mut total = 0u64;
    world.all_reduce_into(&here, &mut total, SystemOperation::sum());
    total
}

/// Says on rank 0 how many process grids were checked and how many values were wrong, and
/// exits non-zero where any was, or where no grid could be checked.
pub fn conclude(world: &SimpleCommunicator, checked: u64, wrong: u64) {
    if world.rank() == 0 {
        println!("{} ranks: {checked} process grids, {wrong} values wrong", world.size());
    }
    if wrong > 0 || checked == 0 {
        std::process::exit(1);
    }
}

/// A deterministic number in [0, 1).
pub fn unit(k: u64) -> f64 {
    ((k as f64 * 12.9898 + 78.233).sin() * 43758.5453).rem_euclid(1.0)
}

/// `count` grains of radius `radius` [m] scattered over a box of `length` [m] in x and y and
/// 3 mm high, with velocities and spins in [0, 1) (m/s, rad/s) and dashpot rates of id / 1000.
pub fn scattered(count: u64, length: [f64; 2], radius: f64) -> Vec<GrainState> {
    (0..count)
        .map(|id| GrainState {
            id,
            position: [length[0] * unit(3 * id), length[1] * unit(3 * id + 1), 3e-3 * unit(3 * id + 2)],
            velocity: [unit(id + 1000), unit(id + 2000), unit(id + 3000)],
            spin: [unit(id + 4000), unit(id + 5000), unit(id + 6000)],
            radius,
            rate: 1e-3 * id as f64,
        })
        .collect()
}
