//! The distributed pressure solve against the one-process one, in one sitting: run it under
//! `mpirun -n N` (`tests/mpi --bench`). Rank 0 first times the serial solver on one thread while
//! the others wait, then every rank times the distributed solve; each is the fastest of
//! `--repeat` solves after two unmeasured ones.
//!
//! `mpirun -n 2 target/release/deps/mpi_poisson-* [--cells 64] [--repeat 20]`

mod common;

use mpi::traits::*;
use saltus_kernels::les::distributed_poisson::DistributedPoisson;
use saltus_kernels::les::grid::Grid;
use saltus_kernels::les::poisson::PoissonSolver;

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (cells, repeat) = common::cells_and_repeat(64, 20);
    let n = [cells; 3];
    let grid = Grid::channel(n, [1.0, 1.0, 1.0], 1.2);
    let f: Vec<f64> = (0..grid.cells()).map(|c| ((c * 7919) % 1000) as f64 / 1000.0 - 0.4995).collect();
    let mut serial_s = 0.0;
    if rank == 0 {
        let mut s = PoissonSolver::new(&grid);
        let mut p = Vec::new();
        serial_s = common::fastest(repeat, || s.solve_into(&f, 1, &mut p));
    }
    world.barrier();
    let (px, py) = if size % 2 == 0 && size > 2 { (size / 2, 2) } else { (size, 1) };
    let solver = DistributedPoisson::new(&grid, px, py, rank).expect("the grid fits the process grid");
    let [xs, ys] = solver.brick();
    let mut local = Vec::new();
    for k in 0..n[2] {
        for j in ys.clone() {
            for i in xs.clone() {
                local.push(f[grid.idx(i, j, k)]);
            }
        }
    }
    let distributed_s = common::fastest(repeat, || {
        world.barrier();
        std::hint::black_box(solver.solve(&world, &local));
    });
    let mut slowest = 0.0;
    world.all_reduce_into(&distributed_s, &mut slowest, mpi::collective::SystemOperation::max());
    if rank == 0 {
        println!(
            "{cells}^3 cells: serial solver, 1 thread {:.3} ms; distributed over {px} x {py} ranks {:.3} ms (slowest rank); serial / distributed {:.2}; {} B sent per solve by rank 0",
            serial_s * 1e3,
            slowest * 1e3,
            serial_s / slowest,
            solver.layout().bytes_per_solve(0)
        );
    }
}
