//! The grains over MPI ranks against one process (run under `mpirun -n N`, N = 1, 2, ...): a
//! crowded fall (grains colliding in a periodic box with gravity tilted across its faces, so
//! that they cross brick faces and the box's seam mid-contact) and a fall onto a bed of fixed
//! grains, dry and in a log-law flow with every fluid force (a grain's Basset history and held
//! forces going with it when it changes rank), stepped on every process grid of N ranks, give
//! every grain's position, velocity and spin the same to the bit as the whole scene in one
//! process; every rank but rank 0 holds the entities of its own grains and ghosts only.

mod common;
use mpi::collective::SystemOperation;
use mpi::traits::*;
use saltus::systems::contacts::ContactTally;
use saltus::systems::ranks::Ranks;
use saltus::systems::run::Simulation;

fn main() {
    let universe = mpi::initialize().expect("MPI initialises");
    let world = universe.world();
    let mut wrong = 0u64;
    for (scene, case) in [
        ("crowded fall", common::crowded_fall("detection = \"cells\"")),
        ("fall onto a fixed bed", onto_bed(false)),
        ("fall onto a fixed bed in a log-law flow", onto_bed(true)),
    ] {
        wrong += compare(&world, scene, &case);
    }
    let mut total = 0u64;
    world.all_reduce_into(&wrong, &mut total, SystemOperation::sum());
    if total > 0 {
        std::process::exit(1);
    }
}

/// The crowded fall's grains, six layers of them, over a square layer of fixed grains of the
/// same size on the floor; `in_flow`: in water flowing over the bed by the log law, with every
/// fluid force, the Basset history among them, and the fluid forces held over 3 DEM steps, so
/// that a grain changing rank must take its history, held forces and fluid sample with it.
fn onto_bed(in_flow: bool) -> saltus::case::Case {
    let (d, spacing, side) = (1.0e-3, 1.05e-3, 14);
    // In water the grains drift across the faces more slowly: gravity tilted further along y.
    let gravity = if in_flow { [30.0, 120.0, -300.0] } else { [30.0, 30.0, -300.0] };
    let mut scene = common::scene::Scene::new("onto_bed", gravity);
    // A fluid step of three DEM steps of 1e-5 s, the fluid forces held over them.
    let (mut step, mut held) = (1.0e-5, "");
    if in_flow {
        scene = scene
            .fluid(
                "log_law",
                (998.2, 1.0016e-3),
                "friction_velocity = 0.05\nroughness_height = 2.5e-3\nbed_level = 1.0e-3\ndisplacement = -2.5e-4\ndepth = 0.1\n",
            )
            .forces(&["drag", "pressure_gradient", "viscous_stress", "added_mass", "rotational_drag"])
            .table("[forces.lift]\nspin = \"tracked\"\n")
            .table("[forces.basset]\nmethod = \"window_tail\"\nwindow_steps = 16\n");
        (step, held) = (3.0e-5, "dem_substeps = 3\ncoupling_substeps = 3");
    }
    let mut scene = scene
        .forces(&["buoyancy_gravity"])
        .contacts(&common::scene::Contacts {
            youngs_modulus: 5.0e6,
            poisson_ratio: 0.25,
            restitution: 0.5,
            friction: 0.5,
            extra: "detection = \"cells\"",
        })
        .floor()
        .periodic(side as f64 * spacing, side as f64 * spacing)
        .lattice([side, side, 6], spacing, [0.525e-3, 0.525e-3, 1.6e-3], 0.02e-3, 5, d, 2650.0)
        .time(step, 4.0e-3, 4.0e-3, held);
    for i in 0..side {
        for j in 0..side {
            let at = |k: usize| (k as f64 + 0.5) * spacing;
            scene = scene.fixed_grain(d, 2650.0, [at(i), at(j), 0.5 * d]);
        }
    }
    scene.case()
}

/// Steps `case` on every process grid of the world's ranks and on rank 0 alone; the number of
/// process grids whose grains differ from the one-process run (on rank 0; zero elsewhere).
fn compare(world: &mpi::topology::SimpleCommunicator, scene: &str, case: &saltus::case::Case) -> u64 {
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let steps = 400;
    // The whole scene in one process, on rank 0.
    // The contact tally (contacts touching, each grain's lowest partner), as frames count it.
    let tallied = |sim: &mut Simulation| sim.world_mut().init_resource::<ContactTally>();
    let tally = |sim: &Simulation| {
        let t = sim.world().resource::<ContactTally>();
        (t.touching, t.lowest_partner.clone())
    };
    let whole = (rank == 0).then(|| {
        let mut sim = Simulation::new(case, None).expect("the case builds");
        tallied(&mut sim);
        for _ in 0..steps {
            assert!(sim.step_once().is_none(), "the one-process run faulted");
        }
        (sim.particles(), tally(&sim))
    });
    let mut wrong = 0u64;
    for px in (1..=size).filter(|p| size % p == 0) {
        let py = size / px;
        let mut sim = Simulation::new(case, None).expect("the case builds");
        tallied(&mut sim);
        let mut ranks = Ranks::new(sim.world_mut(), case, world.duplicate(), px, py).expect("the scene is shared");
        for step in 0..steps {
            if let Some(fault) = sim.step_once() {
                panic!("rank {rank}, {px} x {py}: step {step} faulted: {fault}");
            }
            assert!(!ranks.after_step(sim.world_mut(), false), "a rank faulted");
        }
        // A rank's entities: every grain's on rank 0 (it gathers the scene), its own and its
        // ghosts' elsewhere, none left behind by a grain that went away.
        let entities = sim.world_mut().query::<&saltus::systems::components::ParticleId>().iter(sim.world()).count();
        let grains = case.grains().len();
        let want = if rank == 0 { grains } else { ranks.grains_reached() };
        let mut lean_wrong = u64::from(entities != want || ranks.grains_held() != want);
        if rank != 0 && want >= grains {
            lean_wrong += 1;
        }
        let mut held = [if rank == 0 { 0 } else { entities as u64 }, lean_wrong];
        let mut most = [0u64; 2];
        world.all_reduce_into(&held[..], &mut most[..], SystemOperation::max());
        held = most;
        let mut moved = [ranks.arrivals, ranks.springs_carried];
        let mut total = [0u64; 2];
        world.all_reduce_into(&moved[..], &mut total[..], SystemOperation::sum());
        moved = total;
        let shared = ranks.gather(sim.world_mut());
        ranks.gather_frame(sim.world_mut());
        if let Some((whole, (touching, lowest))) = &whole {
            // Only the moving grains' lowest partners are the tally's (a fixed grain's is none).
            let moving_lowest = |l: &[f64]| shared.iter().map(|g| l[g.id as usize]).collect::<Vec<_>>();
            let (t, l) = tally(&sim);
            if t != *touching || moving_lowest(&l) != moving_lowest(lowest) {
                println!(
                    "{scene}, {px} x {py}: contact tally {t} touching against {touching} in one process, or the lowest partners differ"
                );
                wrong += 1;
            }
            let moving: Vec<_> = whole.iter().filter(|p| p.velocity.norm() > 0.0).collect();
            let same = shared.len() == moving.len()
                && shared.iter().zip(&moving).all(|(g, p)| {
                    g.id == p.id as u64
                        && g.position == [p.position.x, p.position.y, p.position.z]
                        && g.velocity == [p.velocity.x, p.velocity.y, p.velocity.z]
                        && g.spin == [p.spin.x, p.spin.y, p.spin.z]
                });
            let dx = shared
                .iter()
                .zip(&moving)
                .map(|(g, p)| {
                    let d = [g.position[0] - p.position.x, g.position[1] - p.position.y, g.position[2] - p.position.z];
                    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
                })
                .fold(0.0, f64::max);
            println!(
                "{scene}, {px} x {py}: {} moving grains, {steps} steps, {} rebuilds, {} grains changed rank carrying {} springs; max |x - x_one| = {dx:.3e} m: {}",
                shared.len(),
                ranks.rebuilds,
                moved[0],
                moved[1],
                if same { "the same to the bit" } else { "DIFFERENT" }
            );
            if !same {
                wrong += 1;
            }
            if size > 1 {
                let verdict =
                    if held[1] == 0 { "its own grains and ghosts" } else { "NOT its own grains and ghosts only" };
                println!(
                    "{scene}, {px} x {py}: rank 0 holds the scene's {grains} grains, the others at most {}: {verdict}",
                    held[0]
                );
                wrong += held[1];
            }
            if size > 1 && (moved[0] == 0 || moved[1] == 0) {
                println!("{scene}, {px} x {py}: no grain changed rank mid-contact: the test proves nothing");
                wrong += 1;
            }
        }
    }
    wrong
}
