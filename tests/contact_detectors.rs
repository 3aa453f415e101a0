//! The two contact detectors give the same motion: they list the same touching pairs, in another
//! order, so the forces agree to round-off.

use saltus::case::Case;
use saltus::systems::contacts::{CellList, detector};
use saltus::systems::run::{ParticleSnapshot, Simulation};

/// 14 x 14 x 12 grains (D = 1 mm) packed closely enough, and driven hard enough, that they collide
/// within a few dozen steps, in a box periodic in x and y with gravity tilted across the faces.
fn crowded_fall(detection: &str) -> Case {
    let text = format!(
        r#"
name = "detectors"
gravity = [30.0, 20.0, -300.0]
[forces.buoyancy_gravity]
[contacts]
youngs_modulus = 5.0e6
poisson_ratio = 0.25
restitution = 0.5
friction = 0.5
detection = "{detection}"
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
    Case::from_toml_str(&text, "detectors").unwrap()
}

/// The final state, the most candidates listed at once, and the cell list's builds (0 for Rapier).
fn run(detection: &str) -> (Vec<ParticleSnapshot>, usize, u64) {
    let mut sim = Simulation::new(&crowded_fall(detection), None).unwrap();
    let mut most = 0;
    for _ in 0..sim.total_steps() {
        assert!(sim.step_once().is_none());
        most = most.max(detector(sim.world()).unwrap().candidates().len());
    }
    let builds = sim.world().get_resource::<CellList>().map_or(0, |c| c.builds);
    (sim.particles(), most, builds)
}

#[test]
fn the_cell_list_gives_rapiers_motion_to_round_off() {
    let (rapier, rapier_most, _) = run("rapier");
    let (cells, cells_most, builds) = run("cells");
    let d = 1e-3;
    let dx = rapier.iter().zip(&cells).map(|(a, b)| (a.position - b.position).norm()).fold(0.0, f64::max) / d;
    let du = rapier.iter().zip(&cells).map(|(a, b)| (a.velocity - b.velocity).norm()).fold(0.0, f64::max);
    let dw = rapier.iter().zip(&cells).map(|(a, b)| (a.spin - b.spin).norm()).fold(0.0, f64::max);
    let moved = rapier.iter().map(|p| p.velocity.norm()).fold(0.0, f64::max);
    let spun = rapier.iter().map(|p| p.spin.norm()).fold(0.0, f64::max);
    println!(
        "{} grains, 400 steps: max |x_rapier - x_cells| = {dx:.2e} D, max |du| = {du:.2e} m/s (grains up to {moved:.2} m/s), max |dw| = {dw:.2e} rad/s (up to {spun:.0} rad/s); candidates at most {rapier_most} (Rapier) and {cells_most} (cells, {builds} builds)",
        rapier.len()
    );
    // The same pairs summed in another order differ in the last bits; 400 steps of collisions
    // amplify that only so far. A missed or spurious contact would move grains by far more.
    assert!(dx < 1e-11, "positions differ by {dx:e} D");
    assert!(du < 1e-9 * moved, "velocities differ by {du:e} m/s");
    assert!(dw < 1e-9 * spun, "spins differ by {dw:e} rad/s");
    assert!(moved > 0.1 && spun > 10.0, "the grains fell, collided and spun");
    // The list was rebuilt as the grains moved, not built once.
    assert!(builds > 10, "{builds} builds");
}
