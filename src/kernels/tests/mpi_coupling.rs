//! Under `mpirun -n N`: grains sampling the flow on their rank's brick and spreading their
//! reactions there, against one process over the whole grid. On every process grid `px x py =
//! N` of a stretched 12 x 10 x 7 grid, 300 grains scattered over the channel, each owned by the
//! rank whose brick holds its cell: every trilinear sample of u, v, w and a cell-centred field
//! equals the whole grid's to the bit, and after each rank spreads its grains' forces (order-
//! free sums) and folds its halo into its neighbours, every cell of every brick holds the
//! one-process sum to the bit, so a stencil across a face returns its momentum to both sides,
//! each cell's once. Exits non-zero, naming the count of wrong values, where any is.

mod common;
use mpi::traits::*;
use saltus_kernels::les::distributed_coupling::{on_brick, spread_exact};
use saltus_kernels::les::distributed_halo::HaloBrick;
use saltus_kernels::les::exact_sum::ExactSum;
use saltus_kernels::les::grid::Grid;
use saltus_kernels::les::interpolation::{Kernel, Location, Mirror, interpolate, stencil};
use saltus_kernels::les::walls::Walls;
use saltus_kernels::math::Vec3;
use saltus_kernels::rng::SplitMix64;

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let g = Grid::channel([12, 10, 7], [1.2e-2, 1.0e-2, 7.0e-3], 1.5);
    let walls = Walls::OPEN;
    let [nx, ny, nz] = g.n;
    let mut rng = SplitMix64::new(11);
    let field = |levels: usize, rng: &mut SplitMix64| {
        (0..nx * ny * levels).map(|_| rng.uniform(-0.5, 0.5)).collect::<Vec<f64>>()
    };
    let locations = [
        (Location::U, nz, Mirror::Velocity(0)),
        (Location::V, nz, Mirror::Velocity(1)),
        (Location::W, nz + 1, Mirror::Even),
        (Location::Centre, nz, Mirror::Even),
    ];
    let fields: Vec<Vec<f64>> = locations.iter().map(|&(_, levels, _)| field(levels, &mut rng)).collect();
    let grains: Vec<(Vec3, Vec3)> = (0..300)
        .map(|_| {
            let x = Vec3::new(rng.uniform(0.0, 1.2e-2), rng.uniform(0.0, 1.0e-2), rng.uniform(0.0, 7.0e-3));
            (x, Vec3::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)))
        })
        .collect();
    let (mut wrong, mut checked) = (0u64, 0u64);
    for px in (1..=size).filter(|p| size % p == 0) {
        let py = size / px;
        let mut here = 0u64;
        for (d, &(loc, levels, mirror)) in locations.iter().enumerate() {
            let brick = HaloBrick::new([nx, ny], px, py, rank, 1, levels).expect("bricks of at least a cell");
            let [sx, sy, _] = brick.dims();
            // The brick and its halo of the whole field.
            let mut local = vec![0.0; sx * sy * levels];
            for k in 0..levels {
                for j in -1..brick.y.len() as isize + 1 {
                    for i in -1..brick.x.len() as isize + 1 {
                        let gi = (brick.x.start as isize + i).rem_euclid(nx as isize) as usize;
                        let gj = (brick.y.start as isize + j).rem_euclid(ny as isize) as usize;
                        local[brick.at(i, j, k)] = fields[d][gi + nx * (gj + ny * k)];
                    }
                }
            }
            let owned = |x: &Vec3| {
                let (i, j) = ((x.x / g.dx) as usize, (x.y / g.dy) as usize);
                brick.x.contains(&i) && brick.y.contains(&j)
            };
            let mut whole = vec![ExactSum::default(); nx * ny * levels];
            let mut mine = vec![ExactSum::default(); sx * sy * levels];
            for (x, f) in &grains {
                let s = stencil(&g, loc, *x, Kernel::Trilinear);
                spread_exact(&s, &mut whole, f[d.min(2)]);
                if !owned(x) {
                    continue;
                }
                let Some(b) = on_brick(&g, &brick, &s) else {
                    eprintln!("{px} x {py}, rank {rank}: a trilinear stencil of an owned grain left the halo");
                    here += 1;
                    continue;
                };
                if interpolate(&b, &local, &walls, mirror).to_bits()
                    != interpolate(&s, &fields[d], &walls, mirror).to_bits()
                {
                    here += 1;
                }
                spread_exact(&b, &mut mine, f[d.min(2)]);
            }
            brick.fold(&world, &mut mine);
            for k in 0..levels {
                for j in -1..brick.y.len() as isize + 1 {
                    for i in -1..brick.x.len() as isize + 1 {
                        let inside = i >= 0 && j >= 0 && i < brick.x.len() as isize && j < brick.y.len() as isize;
                        let got = mine[brick.at(i, j, k)];
                        let want = if inside {
                            let (gi, gj) = (brick.x.start + i as usize, brick.y.start + j as usize);
                            whole[gi + nx * (gj + ny * k)]
                        } else {
                            ExactSum::default()
                        };
                        if got != want {
                            here += 1;
                        }
                    }
                }
            }
        }
        let total = common::summed(&world, here);
        if rank == 0 {
            println!("{px} x {py}: {total} samples or summed cells differ from one process");
        }
        wrong += total;
        checked += 1;
    }
    common::conclude(&world, checked, wrong);
}
