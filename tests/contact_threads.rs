//! Contact forces on several threads: the same physics as on one, and the same bits on a rerun.

use saltus::case::Case;
use saltus::systems::contacts::detector;
use saltus::systems::run::{ParticleSnapshot, Simulation};

/// 14 x 14 x 12 grains (D = 1 mm) close-packed enough, and driven hard enough, that they collide
/// within a few dozen steps, in a box periodic in x and y with gravity tilted across the faces.
fn crowded_fall(threads: usize, detection: &str) -> Case {
    // The cell list's default skin lists about 3 pairs a grain here, too few for two shares of
    // 4096; a skin of half a diameter reaches the 12 diagonal neighbours of the lattice as well.
    let skin = if detection == "cells" { 0.5 } else { 0.2 };
    let text = format!(
        r#"
name = "threads"
gravity = [30.0, 20.0, -300.0]
[forces.buoyancy_gravity]
[contacts]
youngs_modulus = 5.0e6
poisson_ratio = 0.25
restitution = 0.5
friction = 0.5
threads = {threads}
detection = "{detection}"
skin = {skin}
[[walls]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[domain]
periodic_x = [0.0, 14.7e-3]
periodic_y = [0.0, 14.7e-3]
[particles.lattice]
counts = [14, 14, 12]
spacing = 1.05e-3
origin = [0.525e-3, 0.525e-3, 0.55e-3]
jitter = 0.02e-3
seed = 3
diameter = 1.0e-3
density = 2650.0
[time]
step = 1.0e-5
end = 4.0e-3
output_interval = 4.0e-3
"#
    );
    Case::from_toml_str(&text, "threads").unwrap()
}

fn run(threads: usize, detection: &str) -> (Vec<ParticleSnapshot>, usize) {
    let mut sim = Simulation::new(&crowded_fall(threads, detection), None).unwrap();
    let mut fewest = usize::MAX;
    for _ in 0..sim.total_steps() {
        assert!(sim.step_once().is_none());
        fewest = fewest.min(detector(sim.world()).unwrap().candidates().len());
    }
    (sim.particles(), fewest)
}

#[test]
fn two_threads_give_one_threads_motion_to_round_off_and_repeat_to_the_bit() {
    two_threads_agree_with_one("rapier");
}

#[test]
fn two_threads_on_the_cell_list_give_one_threads_motion_and_repeat_to_the_bit() {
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
    // Sums in another order differ in the last bits; 400 steps of collisions amplify that
    // only so far.
    assert!(dx < 1e-11, "positions differ by {dx:e} D");
    assert!(du < 1e-9 * moved, "velocities differ by {du:e} m/s");
    assert!(moved > 0.1, "the grains fell and collided");
    assert!(two == again, "a rerun on two threads differs");
}
