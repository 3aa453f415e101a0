//! The two contact detectors give the same motion: they list the same touching pairs, in another
//! order, so the forces agree to round-off.

mod common;
use common::crowded_fall;
use saltus::systems::contacts::{CellList, detector};
use saltus::systems::run::{ParticleSnapshot, Simulation};

/// The final state, the most candidates listed at once, and the cell list's builds (0 for Rapier).
fn run(detection: &str) -> (Vec<ParticleSnapshot>, usize, u64) {
    let mut sim = Simulation::new(&crowded_fall(&format!("detection = \"{detection}\"")), None).unwrap();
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
