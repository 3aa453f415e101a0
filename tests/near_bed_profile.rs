//! The LES over a bed of grains the grid does not resolve, its floor the rough-wall law at the
//! bed's zero plane read in the log layer (`bottom = "rough_wall"`, `wall_model_height`): the
//! mean profile in the layer the grains hop in against the law of the bed's roughness.

mod common;

use common::scene::Scene;
use saltus::fluid::LogLaw;
use saltus::saltation::near_bed::compare_with_log_law;
use saltus::systems::les_flow::LesFlow;
use saltus::systems::run::Simulation;

/// Grain diameter [m], the bed's zero plane [m] (the cases' bed top less D/4), its roughness
/// ks = 2.5 D [m] and the driving friction velocity [m/s] (`cases/saltation_les_mobile_t2.toml`).
const D: f64 = 5.0e-4;
const ZERO_PLANE: f64 = 2.367e-3;
const KS: f64 = 2.5 * D;
const U_STAR: f64 = 0.02741;
/// Water at 20 C [m^2/s].
const NU: f64 = 1.0016e-3 / 998.2;

#[test]
fn over_a_wall_model_read_in_the_log_layer_the_near_bed_profile_is_the_rough_wall_law() {
    // The saltation cases' channel (16 mm deep, cells 0.5 mm across) 12 mm wide, 32 uniform
    // levels above the zero plane, the law read at 0.1 of the depth above it; 8 s (12 h/u*)
    // from the law itself, perturbed by half the bulk velocity, profiles from 3 s.
    let case = Scene::new("near_bed_profile", [0.0, 0.0, -9.81])
        .les(
            998.2,
            NU,
            &format!(
                "cells = [32, 24, 32]\nsize = [1.6e-2, 1.2e-2, 1.6e-2]\nbottom = \"rough_wall\"\n\
                 zero_plane = {ZERO_PLANE:e}\nroughness = {KS:e}\nwall_model_height = 1.36e-3\n\
                 friction_velocity = {U_STAR:e}\nclosure = \"wale\"\ninitial = \"rough_wall\"\n\
                 perturbation = 0.5\nseed = 2\nstatistics_from = 3.0"
            ),
        )
        .table("[domain]\nperiodic_x = [0.0, 1.6e-2]\nperiodic_y = [0.0, 1.2e-2]")
        .time(2.0e-3, 8.0, 1.0, "")
        .case();
    let mut sim = Simulation::new(&case, None).unwrap();
    let mut bulk = Vec::new();
    while sim.clock().time < 8.0 - 1e-9 {
        if let Some(f) = sim.step_once() {
            panic!("{f:?}");
        }
        bulk.push(sim.world().resource::<LesFlow>().flow.bulk_velocity());
    }
    let lf = sim.world().resource::<LesFlow>();
    let m = lf.statistics.means(&lf.flow).expect("profiles sampled");
    let h = 1.6e-2 - ZERO_PLANE;
    let fit = compare_with_log_law(&m.z, &m.u, ZERO_PLANE, [D, 0.2 * h], U_STAR, KS, NU).expect("levels in range");
    let law_bulk = LogLaw::rough_wall(U_STAR, KS, 0.0, NU).mean_over(0.0, h);
    let last = &bulk[bulk.len() * 3 / 4..];
    let u_b = last.iter().sum::<f64>() / last.len() as f64;
    let slope = fit.fitted_friction_velocity / U_STAR;
    println!(
        "wall model at 0.1 h: {} levels, slope {slope:.3} u*, ks {:.2} D, rms {:.1} % against ks = 2.5 D; U_b {u_b:.4} m/s against the law's {law_bulk:.4}",
        fit.levels,
        fit.fitted_roughness / D,
        100.0 * fit.rms_deviation
    );
    // The first-cell wall model relaminarises on this grid (slope 3.4 u*, U_b 2.4 times the
    // law's); read in the log layer the flow stays turbulent on the law within these bounds
    // (docs/validation/near-bed-flow.md: 18 mm span, 12-24 s, slope 1.09-1.16 u*, rms 4-6 %).
    assert!(fit.levels >= 4, "{} levels in range", fit.levels);
    assert!((0.95..1.30).contains(&slope), "slope {slope} u*");
    assert!(fit.rms_deviation < 0.10, "rms deviation {}", fit.rms_deviation);
    assert!((u_b / law_bulk - 1.0).abs() < 0.08, "U_b {u_b} against the law's {law_bulk}");
}
