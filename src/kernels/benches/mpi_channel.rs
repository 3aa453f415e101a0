//! The channel flow's step over MPI ranks against the one-process step, in one sitting: run it
//! under `mpirun -n N` (`tests/mpi --bench`). Rank 0 first times the one-process flow on one
//! thread while the others wait, then every rank times the distributed step; each is the
//! fastest of `--repeat` steps after two unmeasured ones, on a turbulent-like perturbed start.
//!
//! `mpirun -n 2 target/release/deps/mpi_channel-* [--cells 64] [--repeat 10]`

mod common;

use mpi::traits::*;
use saltus_kernels::les::distributed_channel::DistributedChannel;
use saltus_kernels::les::initial::perturbed;
use saltus_kernels::les::{ChannelFlow, Closure, Driving, Grid, Walls};

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (cells, repeat) = common::cells_and_repeat(64, 10);
    let n = [cells; 3];
    let (nu, walls, closure) = (1.0e-6, Walls::OPEN, Closure::Wale { constant: 0.325 });
    let grid = Grid::channel(n, [0.0628, 0.0314, 0.01], 1.5);
    let driving = Driving::PressureGradient(0.018f64.powi(2) / 0.01);
    let mean = |z: f64| 0.3 * (z / 0.01).powf(1.0 / 7.0);
    let start = perturbed(&grid, &walls, &mean, 0.25, 0.3, 5.6e-3, 1);
    let mut serial = ChannelFlow::new(grid.clone(), walls, closure, driving, nu);
    serial.vel = start.clone();
    serial.make_solenoidal();
    let dt = serial.stable_dt(0.5);
    let mut serial_s = 0.0;
    if rank == 0 {
        serial_s = common::fastest(repeat, || serial.step(dt));
    }
    world.barrier();
    let (px, py) = if size % 2 == 0 && size > 2 { (size / 2, 2) } else { (size, 1) };
    let mut flow = DistributedChannel::new(&grid, walls, closure, driving, nu, px, py, rank).expect("the grid fits");
    flow.set_velocity(&serial.vel);
    let distributed_s = common::fastest(repeat, || {
        world.barrier();
        flow.step(&world, dt);
    });
    let mut slowest = 0.0;
    world.all_reduce_into(&distributed_s, &mut slowest, mpi::collective::SystemOperation::max());
    if rank == 0 {
        println!(
            "{cells}^3 cells, WALE: one-process step, 1 thread {:.1} ms; distributed over {px} x {py} ranks {:.1} ms (slowest rank); one-process / distributed {:.2}",
            serial_s * 1e3,
            slowest * 1e3,
            serial_s / slowest,
        );
    }
}
