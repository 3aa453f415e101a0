//! Under `mpirun -n N`: after the halo exchange, every halo cell of every rank's brick holds the
//! periodic neighbour's value of a field known everywhere, to the bit, on every process grid
//! `px x py = N` and for halos of 1 and 2 layers (corners included). Exits non-zero, naming the
//! first wrong cell, where one is.

use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus_kernels::les::distributed_halo::HaloBrick;

/// A value unique to each cell of the global grid.
fn value(i: usize, j: usize, k: usize) -> f64 {
    (i as f64 * 1.000_1 + j as f64 * 1000.3 + k as f64 * 1.0e6).sqrt() + 0.5
}

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (mut wrong, mut checked) = (0u64, 0u64);
    for (n, levels) in [([12usize, 10usize], 5usize), ([9, 8], 33)] {
        for halo in [1, 2] {
            for px in (1..=size).filter(|p| size % p == 0) {
                let py = size / px;
                let Ok(b) = HaloBrick::new(n, px, py, rank, halo, levels) else { continue };
                let [sx, sy, _] = b.dims();
                let mut field = vec![f64::NAN; sx * sy * levels];
                for k in 0..levels {
                    for (j, gj) in b.y.clone().enumerate() {
                        for (i, gi) in b.x.clone().enumerate() {
                            field[b.at(i as isize, j as isize, k)] = value(gi, gj, k);
                        }
                    }
                }
                b.exchange(&world, &mut field);
                let h = halo as isize;
                let mut here = 0u64;
                for k in 0..levels {
                    for j in -h..b.y.len() as isize + h {
                        for i in -h..b.x.len() as isize + h {
                            let gi = (b.x.start as isize + i).rem_euclid(n[0] as isize) as usize;
                            let gj = (b.y.start as isize + j).rem_euclid(n[1] as isize) as usize;
                            let (got, want) = (field[b.at(i, j, k)], value(gi, gj, k));
                            if got.to_bits() != want.to_bits() {
                                if here == 0 {
                                    eprintln!(
                                        "{n:?} x {levels}, halo {halo}, {px} x {py}, rank {rank}: cell ({i}, {j}, {k}) {got} against {want}"
                                    );
                                }
                                here += 1;
                            }
                        }
                    }
                }
                let mut total = 0u64;
                world.all_reduce_into(&here, &mut total, SystemOperation::sum());
                wrong += total;
                checked += 1;
                if rank == 0 {
                    println!("{n:?} x {levels} levels, halo {halo}, over {px} x {py}: {total} halo cells wrong");
                }
            }
        }
    }
    if rank == 0 {
        println!("{size} ranks: {checked} exchanges, {wrong} wrong cells");
    }
    if wrong > 0 || checked == 0 {
        std::process::exit(1);
    }
}
