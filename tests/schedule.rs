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

    let mut full = Simulation::new(&settling_case(), None).unwrap();
    assert_eq!(
        full.system_names(),
        [
            "clear_accumulators",
            "sample_fluid",
            "drag_system",
            "buoyancy_gravity_system",
            "added_mass_system",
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
