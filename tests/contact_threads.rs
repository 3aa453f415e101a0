//! Contact forces on several threads: the same bits as on one, and on a rerun.

mod common;
use common::crowded_fall;
use saltus::systems::contacts::detector;
use saltus::systems::run::{ParticleSnapshot, Simulation};

/// The crowded fall on `threads` threads. The cell list's default skin lists about 3 pairs a
/// grain there, too few for two shares of 4096; a skin of half a diameter reaches the 12
/// diagonal neighbours of the lattice as well.
fn case(threads: usize, detection: &str) -> saltus::case::Case {
    let skin = if detection == "cells" { 0.5 } else { 0.2 };
    crowded_fall(&format!("threads = {threads}\ndetection = \"{detection}\"\nskin = {skin}"))
}

/// Steps from outside the worker pool, or (`inside`) with the stepping thread in it, as a run
/// steps.
fn run(threads: usize, detection: &str, inside: bool) -> (Vec<ParticleSnapshot>, usize) {
    let mut sim = Simulation::new(&case(threads, detection), None).unwrap();
    let mut fewest = usize::MAX;
    let mut go = |sim: &mut Simulation| {
        for _ in 0..sim.total_steps() {
            assert!(sim.step_once().is_none());
            fewest = fewest.min(detector(sim.world()).unwrap().candidates().len());
        }
    };
    if inside {
        sim.in_step_pool(go)
    } else {
        go(&mut sim)
    }
    (sim.particles(), fewest)
}

#[test]
fn two_threads_give_one_threads_motion_to_the_bit_and_repeat_it() {
    two_threads_agree_with_one("rapier");
}

#[test]
fn two_threads_on_the_cell_list_give_one_threads_motion_to_the_bit() {
    two_threads_agree_with_one("cells");
}

fn two_threads_agree_with_one(detection: &str) {
    let (one, fewest) = run(1, detection, false);
    let (two, _) = run(2, detection, false);
    let (again, _) = run(2, detection, true);
    // Two shares of at least 4096 candidates each: the threaded walk ran at every step.
    assert!(fewest >= 8192, "only {fewest} candidates: the list was walked on one thread");
    let d = 1e-3;
    let dx = one.iter().zip(&two).map(|(a, b)| (a.position - b.position).norm()).fold(0.0, f64::max) / d;
    let du = one.iter().zip(&two).map(|(a, b)| (a.velocity - b.velocity).norm()).fold(0.0, f64::max);
    let moved = one.iter().map(|p| p.velocity.norm()).fold(0.0, f64::max);
    println!(
        "{detection}: {} grains, 400 steps, >= {fewest} candidates: max |x_1 - x_2| = {dx:.2e} D, max |u_1 - u_2| = {du:.2e} m/s (grains up to {moved:.2} m/s)",
        one.len()
    );
    // The list is summed in the same two lanes, added in the same order, on one thread or two.
    assert!(moved > 0.1, "the grains fell and collided");
    assert!(dx == 0.0 && du == 0.0 && one == two, "one and two threads differ: {dx:e} D, {du:e} m/s");
    assert!(two == again, "a rerun on two threads, stepping inside their pool, differs");
}

/// Every pass over the grains (integration and its periodic wrap, spins, weight, the contact
/// system's copy of the grains and hand-off of the sums, the cell list's copy and pair search)
/// is cut into shares once there are `MIN_ROWS_PER_THREAD` grains per thread: a fall of 4800
/// grains on two threads runs each of them in two shares, through rebuilds of the list and
/// grains crossing the periodic faces, and must give one thread's bits.
#[test]
fn two_threads_sharing_every_pass_over_the_grains_give_one_threads_bits() {
    let run = |threads: usize| {
        let mut c = case(threads, "cells");
        let side = 20;
        let lattice = c.particles.lattice.as_mut().unwrap();
        lattice.counts = [side, side, 12];
        let length = side as f64 * lattice.spacing;
        c.domain.periodic_x = Some([0.0, length]);
        c.domain.periodic_y = Some([0.0, length]);
        c.time.end = 2.0e-3;
        // Driven sideways hard enough that the grains by the far faces cross them.
        c.gravity = [3000.0, 2000.0, -300.0];
        let mut sim = Simulation::new(&c, None).unwrap();
        let start = sim.particles();
        for _ in 0..sim.total_steps() {
            assert!(sim.step_once().is_none());
        }
        let builds = sim.world().resource::<saltus::systems::contacts::CellList>().builds;
        let end = sim.particles();
        // Every grain drifts toward +x: one that ends behind where it began crossed the face.
        let crossed = start.iter().zip(&end).filter(|(a, b)| b.position.x < a.position.x).count();
        (end, builds, crossed)
    };
    let (one, builds, crossed) = run(1);
    let (two, _, _) = run(2);
    let shares = saltus::systems::rows::threads_for(one.len(), 2);
    assert_eq!(shares, 2, "{} grains: too few for two shares", one.len());
    assert!(builds >= 3, "only {builds} builds of the cell list");
    assert!(crossed > 100, "only {crossed} grains crossed the periodic face");
    let dx = one.iter().zip(&two).map(|(a, b)| (a.position - b.position).norm()).fold(0.0, f64::max);
    println!("{} grains, {builds} builds, {crossed} crossed x's face: max |x_1 - x_2| = {dx:.2e} m", one.len());
    assert!(one == two, "one and two threads differ by up to {dx:e} m");
}
