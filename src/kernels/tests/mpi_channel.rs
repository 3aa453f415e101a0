//! Under `mpirun -n N`: the channel flow advanced over the ranks, each its brick, is the
//! one-process flow to the bit (velocity and pressure, every cell of every brick) after an
//! interval of a few steps (as many as the Courant number allows, the same count) from a
//! perturbed turbulent start, on every process grid `px x py = N`, over a resting
//! wall (also under a bed's plane-averaged fluid fraction) and over the rough-wall law's floor,
//! the latter two with a momentum source (a grains' reaction stand-in, each brick given its
//! part); and what grains sample of it (pressure
//! gradient, stress divergence, vorticity, the driving), the brick's halo included, and the
//! samples of grains in the brick's cells. Exits
//! non-zero, naming the first differing cell.

use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus_kernels::les::distributed_channel::DistributedChannel;
use saltus_kernels::les::distributed_coupling::sample_on_brick;
use saltus_kernels::les::fluid_fraction::FluidFraction;
use saltus_kernels::les::initial::perturbed;
use saltus_kernels::les::interpolation::Kernel;
use saltus_kernels::les::sample::{Derived, sample};
use saltus_kernels::les::{ChannelFlow, Closure, Driving, Grid, Velocity, Wall, Walls};
use saltus_kernels::math::Vec3;
use saltus_kernels::rng::SplitMix64;

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let nu = 1.0e-6;
    let wale = Closure::Wale { constant: 0.325 };
    let smagorinsky = Closure::Smagorinsky { constant: 0.1, a_plus: 25.0 };
    let u_star: f64 = 0.02;
    let by_gradient = Driving::PressureGradient(u_star * u_star / 0.01);
    let scenes = [
        ("resting wall", [12usize, 10, 9], Walls::OPEN, false, by_gradient, wale, false),
        ("a bed's fluid fraction, with a source", [12, 10, 9], Walls::OPEN, true, by_gradient, wale, true),
        (
            "closed channel at a held bulk velocity, Smagorinsky",
            [8, 12, 10],
            Walls::CLOSED,
            false,
            Driving::BulkVelocity(0.2),
            smagorinsky,
            false,
        ),
        (
            "rough-wall floor, with a source",
            [9, 8, 12],
            Walls { bottom: Wall::Rough { roughness: 5.0e-4, nu, sample: 0 }, top: Wall::FreeSlip },
            true,
            by_gradient,
            smagorinsky,
            false,
        ),
    ];
    // A source on every face of a component, different everywhere [m/s^2].
    let source_at = |c: usize, component: usize| -0.05 * ((c * 31 + component * 7) % 17) as f64 / 17.0;
    let (mut differing, mut checked) = (0u64, 0u64);
    for (name, n, walls, with_source, driving, closure, fraction) in scenes {
        let grid = Grid::channel(n, [0.02, 0.012, 0.01], 1.3);
        let mut serial = ChannelFlow::new(grid.clone(), walls, closure, driving, nu);
        // A bed in the lowest three levels: 0.4 in it, 0.7 at its top, open above.
        let eps = fraction.then(|| {
            FluidFraction::of_levels((0..n[2]).map(|k| [0.4, 0.4, 0.7].get(k).copied().unwrap_or(1.0)).collect())
        });
        serial.set_fluid_fraction(eps.clone());
        let mean = |z: f64| 0.3 * (z / 0.01).powf(1.0 / 7.0);
        serial.vel = perturbed(&grid, &walls, &mean, 0.25, 0.3, 4.0e-3, 7);
        serial.make_solenoidal();
        let start = serial.vel.clone();
        if with_source {
            let q = serial.source_mut();
            for (component, field) in [&mut q.u, &mut q.v, &mut q.w].into_iter().enumerate() {
                for (c, x) in field.iter_mut().enumerate() {
                    *x = source_at(c, component);
                }
            }
        }
        // Four steps' worth at the Courant number 0.6, in as many steps as `advance` takes.
        let (cfl, dt) = (0.6, serial.stable_dt(0.6));
        let interval = 4.0 * dt;
        let steps = serial.advance(interval, cfl).expect("a stable start") as usize;
        for px in (1..=size).filter(|p| size % p == 0) {
            let py = size / px;
            let mut flow = match DistributedChannel::new(&grid, walls, closure, driving, nu, px, py, rank) {
                Ok(f) => f,
                Err(e) => {
                    if rank == 0 {
                        println!("{name} {n:?} over {px} x {py}: refused ({e})");
                    }
                    continue;
                }
            };
            flow.set_fluid_fraction(eps.clone());
            flow.set_velocity(&start);
            if with_source {
                flow.source = Velocity::zeros(flow.local_grid());
                let [bx, by] = flow.brick();
                for k in 0..=n[2] {
                    for (j, gj) in by.clone().enumerate() {
                        for (i, gi) in bx.clone().enumerate() {
                            let (l, g) = (flow.at(i as isize, j as isize, k), gi + n[0] * (gj + n[1] * k));
                            if k < n[2] {
                                flow.source.u[l] = serial.source.u[g];
                                flow.source.v[l] = serial.source.v[g];
                            }
                            flow.source.w[l] = serial.source.w[g];
                        }
                    }
                }
            }
            let taken = flow.advance(&world, interval, cfl).expect("a stable start") as usize;
            if taken != steps {
                eprintln!("{name} over {px} x {py}: {taken} steps against {steps} in one process");
                differing += 1;
                continue;
            }
            let per_step = saltus_kernels::les::pencils::HALO_EXCHANGES_PER_STEP.map(|e| (e * steps) as u64);
            assert_eq!(flow.exchanges, per_step, "the exchanges the planner counts");
            let [bx, by] = flow.brick();
            let mut here = 0u64;
            for k in 0..=n[2] {
                for (j, gj) in by.clone().enumerate() {
                    for (i, gi) in bx.clone().enumerate() {
                        let (l, g) = (flow.at(i as isize, j as isize, k), gi + n[0] * (gj + n[1] * k));
                        let mut pairs = vec![("w", flow.vel.w[l], serial.vel.w[g])];
                        if k < n[2] {
                            pairs.push(("u", flow.vel.u[l], serial.vel.u[g]));
                            pairs.push(("v", flow.vel.v[l], serial.vel.v[g]));
                            pairs.push(("p", flow.pressure[l], serial.pressure[g]));
                        }
                        for (what, got, want) in pairs {
                            if got.to_bits() != want.to_bits() {
                                if here == 0 {
                                    eprintln!(
                                        "{name} over {px} x {py}, rank {rank}: {what} at ({gi}, {gj}, {k}) {got:e} against {want:e}"
                                    );
                                }
                                here += 1;
                            }
                        }
                    }
                }
            }
            // What grains sample: the brick's derived fields, its halo too, the one process's.
            let derived = flow.derived(&world);
            let whole = Derived::of(&serial);
            here += u64::from(derived.forcing.to_bits() != whole.forcing.to_bits());
            let (sx, sy) = (bx.len() as isize, by.len() as isize);
            for k in 0..=n[2] {
                for j in -1..sy + 1 {
                    for i in -1..sx + 1 {
                        let gi = (bx.start as isize + i).rem_euclid(n[0] as isize) as usize;
                        let gj = (by.start as isize + j).rem_euclid(n[1] as isize) as usize;
                        let (l, g) = (flow.at(i, j, k), gi + n[0] * (gj + n[1] * k));
                        let mut pairs =
                            vec![(derived.grad_p.w[l], whole.grad_p.w[g]), (derived.div_tau.w[l], whole.div_tau.w[g])];
                        if k < n[2] {
                            pairs.extend([
                                (derived.grad_p.u[l], whole.grad_p.u[g]),
                                (derived.grad_p.v[l], whole.grad_p.v[g]),
                                (derived.div_tau.u[l], whole.div_tau.u[g]),
                                (derived.div_tau.v[l], whole.div_tau.v[g]),
                            ]);
                            pairs.extend((0..3).map(|d| (derived.vorticity[d][l], whole.vorticity[d][g])));
                        }
                        let wrong = pairs.iter().filter(|(a, b)| a.to_bits() != b.to_bits()).count();
                        if wrong > 0 && here == 0 {
                            eprintln!(
                                "{name} over {px} x {py}, rank {rank}: derived fields at ({gi}, {gj}, {k}) differ"
                            );
                        }
                        here += wrong as u64;
                    }
                }
            }
            // A grain in a brick cell samples there what one process samples (trilinear).
            let mut rng = SplitMix64::new(5);
            let [lx, ly, lz] = grid.lengths();
            for _ in 0..200 {
                let x = Vec3::new(rng.uniform(0.0, lx), rng.uniform(0.0, ly), rng.uniform(0.0, lz));
                let (i, j) = ((x.x / grid.dx) as usize, (x.y / grid.dy) as usize);
                if !(bx.contains(&i) && by.contains(&j)) {
                    continue;
                }
                let want = sample(&serial, &whole, x, Kernel::Trilinear, 998.2);
                if sample_on_brick(&flow, &derived, x, Kernel::Trilinear, 998.2) != Some(want) {
                    if here == 0 {
                        eprintln!("{name} over {px} x {py}, rank {rank}: the sample at {x:?} differs");
                    }
                    here += 1;
                }
            }
            let mut total = 0u64;
            world.all_reduce_into(&here, &mut total, SystemOperation::sum());
            differing += total;
            checked += 1;
            if rank == 0 {
                println!("{name} {n:?}, {steps} steps of {dt:.3e} s over {px} x {py}: {total} values differ");
            }
        }
    }
    if rank == 0 {
        println!("{size} ranks: {checked} process grids, {differing} differing values");
    }
    if differing > 0 || checked == 0 {
        std::process::exit(1);
    }
}
