//! Under `mpirun -n N`: one fluid interval of two-way coupling over the ranks against one
//! process. 150 grains in a perturbed channel flow (12 x 10 x 9 cells, WALE), each owned by the
//! rank whose brick holds its cell, sample the flow on their brick (`sample_on_brick`) and
//! return a reaction made of what they sampled (a drag toward rest, `-beta u`), spread on the
//! brick in order-free sums and folded into the neighbours' cells; the sums over the interval
//! become the flow's source and both flows advance over the interval at the Courant limit.
//! On every process grid `px x py = N`, with a halo of one layer and of three, every sample, the step count and every cell's velocity
//! and pressure after the interval equal the one-process run's to the bit. Exits non-zero
//! where any differs.

mod common;
use mpi::traits::*;
use saltus_kernels::les::distributed_channel::DistributedChannel;
use saltus_kernels::les::distributed_coupling::{on_brick, sample_on_brick, spread_exact};
use saltus_kernels::les::exact_sum::ExactSum;
use saltus_kernels::les::initial::perturbed;
use saltus_kernels::les::interpolation::{Kernel, Location, stencil};
use saltus_kernels::les::sample::{Derived, sample};
use saltus_kernels::les::{ChannelFlow, Closure, Driving, Grid, Velocity, Walls};
use saltus_kernels::math::Vec3;
use saltus_kernels::rng::SplitMix64;

const RHO: f64 = 998.2;

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let (nu, n) = (1.0e-6, [12usize, 10, 9]);
    let grid = Grid::channel(n, [0.02, 0.012, 0.01], 1.3);
    let (walls, closure, driving) = (Walls::OPEN, Closure::Wale { constant: 0.325 }, Driving::PressureGradient(0.04));
    let mut serial = ChannelFlow::new(grid.clone(), walls, closure, driving, nu);
    let mean = |z: f64| 0.3 * (z / 0.01).powf(1.0 / 7.0);
    serial.vel = perturbed(&grid, &walls, &mean, 0.25, 0.3, 4.0e-3, 7);
    serial.make_solenoidal();
    let start = serial.vel.clone();
    let mut rng = SplitMix64::new(17);
    let [lx, ly, lz] = grid.lengths();
    let grains: Vec<Vec3> =
        (0..150).map(|_| Vec3::new(rng.uniform(0.0, lx), rng.uniform(0.0, ly), rng.uniform(0.0, lz))).collect();
    // A drag toward rest per grain [kg/s], the interval [s] and the reaction's scale.
    let (beta, interval, cfl) = (2.0e-4, 8.0e-3, 0.6);
    let locations = [Location::U, Location::V, Location::W];
    // One process: sample, reactions in order-free sums, the source, the interval.
    let whole_derived = Derived::of(&serial);
    let samples: Vec<Vec3> =
        grains.iter().map(|x| sample(&serial, &whole_derived, *x, Kernel::Trilinear, RHO).velocity).collect();
    let mut whole = [n[2], n[2], n[2] + 1].map(|levels| vec![ExactSum::default(); n[0] * n[1] * levels]);
    for (x, u) in grains.iter().zip(&samples) {
        // The fluid's momentum over density lost to the grain's drag, `-beta u dt / rho`.
        let impulse = -*u * beta * interval / RHO;
        for (d, loc) in locations.into_iter().enumerate() {
            spread_exact(&stencil(&grid, loc, *x, Kernel::Trilinear), &mut whole[d], impulse[d]);
        }
    }
    let as_source = |sums: &[ExactSum]| sums.iter().map(|s| s.value() / interval).collect::<Vec<f64>>();
    *serial.source_mut() = Velocity { u: as_source(&whole[0]), v: as_source(&whole[1]), w: as_source(&whole[2]) };
    let steps = serial.advance(interval, cfl).expect("a stable interval");
    let (mut wrong, mut checked) = (0u64, 0u64);
    // Every process grid, with the flow's own halo and the wider one of a coupled run over ranks.
    let grids = (1..=size).filter(|p| size % p == 0).flat_map(|px| [(px, 1), (px, 3)]);
    for (px, halo) in grids {
        let py = size / px;
        let built = DistributedChannel::with_halo(&grid, walls, closure, driving, nu, [px, py, rank], halo);
        let Ok(mut flow) = built else { continue };
        flow.set_velocity(&start);
        let mut here = 0u64;
        let derived = flow.derived(&world);
        let [bx, by] = flow.brick();
        let [cells, faces] = flow.halo_bricks();
        let (cells, faces) = (cells.clone(), faces.clone());
        let [sx, sy, _] = cells.dims();
        let mut mine = [n[2], n[2], n[2] + 1].map(|levels| vec![ExactSum::default(); sx * sy * levels]);
        for (x, want) in grains.iter().zip(&samples) {
            let (i, j) = ((x.x / grid.dx) as usize, (x.y / grid.dy) as usize);
            if !(bx.contains(&i) && by.contains(&j)) {
                continue;
            }
            let u = sample_on_brick(&flow, &derived, *x, Kernel::Trilinear, RHO)
                .expect("a stencil within the halo")
                .velocity;
            here += u64::from(u != *want);
            let impulse = -u * beta * interval / RHO;
            for (d, loc) in locations.into_iter().enumerate() {
                let brick = if loc == Location::W { &faces } else { &cells };
                let s = on_brick(&grid, brick, &stencil(&grid, loc, *x, Kernel::Trilinear)).expect("within the halo");
                spread_exact(&s, &mut mine[d], impulse[d]);
            }
        }
        cells.fold(&world, &mut mine[0]);
        cells.fold(&world, &mut mine[1]);
        faces.fold(&world, &mut mine[2]);
        flow.source = Velocity { u: as_source(&mine[0]), v: as_source(&mine[1]), w: as_source(&mine[2]) };
        let taken = flow.advance(&world, interval, cfl).expect("a stable interval");
        here += u64::from(taken != steps);
        for k in 0..=n[2] {
            for (j, gj) in by.clone().enumerate() {
                for (i, gi) in bx.clone().enumerate() {
                    let (l, g) = (flow.at(i as isize, j as isize, k), gi + n[0] * (gj + n[1] * k));
                    let mut pairs = vec![(flow.vel.w[l], serial.vel.w[g])];
                    if k < n[2] {
                        pairs.extend([
                            (flow.vel.u[l], serial.vel.u[g]),
                            (flow.vel.v[l], serial.vel.v[g]),
                            (flow.pressure[l], serial.pressure[g]),
                        ]);
                    }
                    here += pairs.iter().filter(|(a, b)| a.to_bits() != b.to_bits()).count() as u64;
                }
            }
        }
        let total = common::summed(&world, here);
        if rank == 0 {
            println!(
                "coupled interval over {px} x {py}, halo {halo}: {steps} LES steps, {total} samples, step counts or cells differ"
            );
        }
        wrong += total;
        checked += 1;
    }
    common::conclude(&world, checked, wrong);
}
