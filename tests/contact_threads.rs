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

fn run(threads: usize, detection: &str) -> (Vec<ParticleSnapshot>, usize) {
    let mut sim = Simulation::new(&case(threads, detection), None).unwrap();
    let mut fewest = usize::MAX;
    for _ in 0..sim.total_steps() {
        assert!(sim.step_once().is_none());
        fewest = fewest.min(detector(sim.world()).unwrap().candidates().len());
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
    let (one, fewest) = run(1, detection);
    let (two, _) = run(2, detection);
    let (again, _) = run(2, detection);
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
    assert!(two == again, "a rerun on two threads differs");
}
