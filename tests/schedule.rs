//! The schedule holds only what the case switched on, and runs are reproducible.

mod common;
use common::*;
use saltus::systems::components::{AddedMass, Drag, FluidAtParticle};
use saltus::systems::run::Simulation;

#[test]
fn schedule_and_components_hold_only_the_forces_the_case_switched_on() {
    let mut case = settling_case();
    case.forces.drag = None;
    case.forces.added_mass = None;
    let mut sim = Simulation::new(&case, None).unwrap();
    let names = sim.system_names();
    assert_eq!(
        names,
        ["clear_accumulators", "buoyancy_gravity_system", "integrate_particles", "advance_clock", "check_finite"]
    );
    let world = sim.world_mut();
    assert_eq!(world.query::<&Drag>().iter(world).count(), 0);
    assert_eq!(world.query::<&AddedMass>().iter(world).count(), 0);
    assert_eq!(world.query::<&FluidAtParticle>().iter(world).count(), 0);

    // Still water: the sample is zeros (left as the grains start) and so is the added mass's
    // fluid force (its inertia stays, in the integrator).
    let mut full = Simulation::new(&settling_case(), None).unwrap();
    assert_eq!(
        full.system_names(),
        ["clear_accumulators", "buoyancy_gravity_system", "integrate_particles", "advance_clock", "check_finite"]
    );
    let world = full.world_mut();
    assert_eq!(world.query::<&AddedMass>().iter(world).count(), 1);

    // An accelerating flow: both act, and held over a coupling interval they run between
    // setting the accumulator aside and holding their sum (the drag's coefficient is held by
    // the integrator itself).
    let mut held = settling_case();
    held.fluid.kind = saltus::case::FluidKind::Uniform;
    held.fluid.velocity = Some([0.0; 3]);
    held.fluid.acceleration = Some([0.1, 0.0, 0.0]);
    held.time.step *= 10.0;
    held.time.dem_substeps = 10;
    held.validate().unwrap();
    assert_eq!(
        Simulation::new(&held, None).unwrap().system_names(),
        [
            "clear_accumulators",
            "sample_fluid",
            "buoyancy_gravity_system",
            "added_mass_system",
            "integrate_particles",
            "advance_clock",
            "check_finite"
        ]
    );
    held.time.coupling_substeps = 10;
    held.validate().unwrap();
    assert_eq!(
        Simulation::new(&held, None).unwrap().system_names(),
        [
            "clear_accumulators",
            "sample_fluid",
            "set_contact_aside",
            "buoyancy_gravity_system",
            "added_mass_system",
            "hold_forces",
            "apply_held_forces",
            "integrate_particles",
            "advance_clock",
            "check_finite"
        ]
    );
}

#[test]
fn gravity_only_grain_falls_as_free_fall_in_vacuum_with_buoyancy() {
    // With drag and added mass off, a = g (1 - rho_f/rho_p); the trapezoidal position of an
    // explicit-velocity step errs by g' dt t / 2, which shrinks with dt.
    let mut case = settling_case();
    case.forces.drag = None;
    case.forces.added_mass = None;
    case.time.end = 0.1;
    let mut sim = Simulation::new(&case, None).unwrap();
    let s = sim.run(|_| {}).unwrap();
    let g_eff = 9.81 * (1.0 - 998.2 / 2650.0);
    let u = s.particles[0].velocity.z;
    assert!((u + g_eff * 0.1).abs() < 1e-12 * g_eff, "u = {u}");
    let drop = 0.05 - s.particles[0].position.z;
    let exact = 0.5 * g_eff * 0.01;
    assert!((drop - exact).abs() <= 0.5 * g_eff * case.time.step * 0.1 + 1e-15, "drop {drop} vs {exact}");
}

#[test]
fn same_case_and_seed_give_bit_identical_results_and_another_seed_differs() {
    let mut case = settling_case();
    case.particles.generator = Some(saltus::case::GeneratorSpec {
        count: 50,
        seed: 3,
        diameter: 4e-4,
        density: 2650.0,
        region_min: [0.0, 0.0, 0.0],
        region_max: [0.01, 0.01, 0.01],
        velocity: [0.01, 0.0, 0.0],
    });
    case.time.end = 0.02;
    let run = |c: &saltus::case::Case| Simulation::new(c, None).unwrap().run(|_| {}).unwrap().particles;
    let a = run(&case);
    let b = run(&case);
    assert_eq!(a.len(), 51);
    assert!(a.iter().zip(&b).all(|(p, q)| p.position == q.position && p.velocity == q.velocity));
    case.particles.generator.as_mut().unwrap().seed = 4;
    let c = run(&case);
    assert!(a.iter().zip(&c).skip(1).any(|(p, q)| p.position != q.position));
}

#[test]
fn a_scene_without_basset_carries_no_history_and_runs_no_basset_system() {
    use saltus::systems::footprint::grain_footprints;
    let mut without = Simulation::new(&settling_case(), None).unwrap();
    assert!(!without.system_names().iter().any(|n| n == "basset_system"));
    let classes = grain_footprints(without.world_mut());
    assert_eq!(classes.len(), 1);
    assert!(!classes[0].carries("Basset"));
    assert_eq!(classes[0].components.iter().map(|c| c.heap_bytes).sum::<usize>(), 0, "nothing on the heap");

    // The same grain with a 64-step window: the history component, a system, and a heap bound of
    // the window's increments (64 x 24 B) that a run longer than the window reaches and keeps.
    let mut case = settling_case();
    case.forces.basset = Some(saltus::case::BassetSpec {
        method: saltus::forces::basset::BassetMethod::WindowTail,
        history_steps: None,
        window_steps: Some(64),
        record_every: None,
    });
    case.time.end = 300.0 * case.time.step;
    let mut with = Simulation::new(&case, None).unwrap();
    assert!(with.system_names().iter().any(|n| n == "basset_system"));
    let class = grain_footprints(with.world_mut()).remove(0);
    let history = class.components.iter().find(|c| c.name == "Basset").expect("the grain carries its history");
    assert_eq!(history.heap_bytes, 64 * 24);
    with.run(|_| {}).unwrap();
    let world = with.world_mut();
    let b = world.query::<&saltus::systems::components::Basset>().single(world).unwrap();
    let held = b.history.heap_bytes() - std::mem::size_of_val(&b.history);
    println!("history after 300 steps: {held} B on the heap, bound {} B", history.heap_bytes);
    assert!(held <= history.heap_bytes && held >= history.heap_bytes / 2, "{held}");
}

#[test]
fn fixed_bed_grains_carry_no_history_and_no_added_mass() {
    use saltus::systems::footprint::grain_footprints;
    let case = saltus::case::Case::load(&repo_path("cases/saltation_loglaw_hex_t2.toml")).unwrap();
    assert!(case.forces.basset.is_some() && case.forces.added_mass.is_some());
    let mut sim = Simulation::new(&case, None).unwrap();
    let classes = grain_footprints(sim.world_mut());
    let moving: Vec<_> = classes.iter().filter(|c| !c.fixed).collect();
    let fixed: Vec<_> = classes.iter().filter(|c| c.fixed).collect();
    assert!(!moving.is_empty() && !fixed.is_empty());
    for c in &moving {
        assert!(c.carries("Basset") && c.carries("AddedMass"), "{c:?}");
    }
    for c in &fixed {
        assert!(!c.carries("Basset") && !c.carries("AddedMass") && c.carries("Fixed"), "{c:?}");
        assert!(c.bytes_per_grain() < moving[0].bytes_per_grain(), "a bed grain weighs less than a moving one");
    }
}
