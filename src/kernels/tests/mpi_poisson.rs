//! Under `mpirun -n N`: the Poisson solve distributed over every process grid `px x py = N`
//! gives the one-process solver's answer to the bit, on grids with odd and even cell counts and
//! stretched levels, and each rank sends the bytes its layout counts. Exits non-zero, naming the
//! grid, the process grid and the first differing cell or count, where it does not.

use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus_kernels::les::distributed_poisson::DistributedPoisson;
use saltus_kernels::les::grid::Grid;
use saltus_kernels::les::poisson::{PoissonSolver, laplacian};

/// A right-hand side with every wavenumber in it and zero volume integral (the Neumann
/// problem's solvability condition).
fn right_hand_side(g: &Grid) -> Vec<f64> {
    let [nx, ny, nz] = g.n;
    let mut f = vec![0.0; g.cells()];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let x = (i * 7 + j * 13 + k * 29) as f64;
                f[g.idx(i, j, k)] = (0.37 * x).sin() + 0.5 * (1.9 * x * x / 97.0).cos();
            }
        }
    }
    let volume: f64 = (0..nz).map(|k| g.dz(k)).sum::<f64>() * (nx * ny) as f64;
    let mean = (0..g.cells()).map(|c| f[c] * g.dz(c / (nx * ny))).sum::<f64>() / volume;
    f.iter_mut().for_each(|v| *v -= mean);
    f
}

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let mut failures = 0u64;
    let mut checked = 0u64;
    for n in [[12, 10, 9], [9, 8, 6], [16, 6, 33], [8, 12, 4]] {
        let grid = Grid::channel(n, [1.0, 0.7, 0.4], 1.3);
        let f = right_hand_side(&grid);
        let serial = PoissonSolver::new(&grid).solve(&f, 1);
        let residual = laplacian(&grid, &serial).iter().zip(&f).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(residual < 1e-9, "{n:?}: the serial solve's residual {residual:e}");
        for px in (1..=size).filter(|p| size % p == 0) {
            let py = size / px;
            let solver = match DistributedPoisson::new(&grid, px, py, rank) {
                Ok(s) => s,
                Err(e) => {
                    if rank == 0 {
                        println!("{n:?} over {px} x {py}: refused ({e})");
                    }
                    continue;
                }
            };
            let [xs, ys] = solver.brick();
            let cell = |i: usize, j: usize, k: usize| grid.idx(i, j, k);
            let mut local = Vec::new();
            for k in 0..n[2] {
                for j in ys.clone() {
                    for i in xs.clone() {
                        local.push(f[cell(i, j, k)]);
                    }
                }
            }
            let p = solver.solve(&world, &local);
            let mut at = 0;
            let mut differ = 0u64;
            for k in 0..n[2] {
                for j in ys.clone() {
                    for i in xs.clone() {
                        let want = serial[cell(i, j, k)];
                        if p[at].to_bits() != want.to_bits() {
                            if differ == 0 {
                                eprintln!(
                                    "{n:?} over {px} x {py}, rank {rank}: cell ({i}, {j}, {k}) {:e} against the serial {want:e}",
                                    p[at]
                                );
                            }
                            differ += 1;
                        }
                        at += 1;
                    }
                }
            }
            // What went over the wire is what the layout counts (the planner's figure).
            if solver.bytes_sent() != solver.layout().bytes_per_solve(rank) {
                eprintln!(
                    "{n:?} over {px} x {py}, rank {rank}: sent {} B, the layout counts {} B",
                    solver.bytes_sent(),
                    solver.layout().bytes_per_solve(rank)
                );
                differ += 1;
            }
            let mut total = 0u64;
            world.all_reduce_into(&differ, &mut total, SystemOperation::sum());
            failures += total;
            checked += 1;
            if rank == 0 {
                println!("{n:?} over {px} x {py}: {total} cells differ from the serial solve");
            }
        }
    }
    if rank == 0 {
        println!("{size} ranks: {checked} process grids, {failures} differing cells");
    }
    if failures > 0 || checked == 0 {
        std::process::exit(1);
    }
}
