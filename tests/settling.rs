//! The settling grain of anchors section 2, through the whole schedule.

mod common;
use common::*;

/// Schiller–Naumann terminal velocity of the 0.5 mm quartz grain (anchors section 2) [m/s].
const W_T: f64 = 0.0785;

#[test]
fn settling_grain_reaches_schiller_naumann_terminal_velocity_within_0_3_percent() {
    let case = settling_case();
    let history = vertical_velocity_history(&case);
    let final_u = history.last().unwrap().1;
    println!("terminal velocity {:.6} m/s vs {W_T} (anchor)", -final_u);
    assert!(final_u < 0.0, "the grain sinks");
    assert!((-final_u / W_T - 1.0).abs() < 3e-3, "w_t = {}", -final_u);
}

#[test]
fn time_to_63_percent_of_terminal_matches_anchor_with_and_without_added_mass() {
    let with = settling_case();
    let mut without = settling_case();
    without.forces.added_mass = None;
    let w_t = saltus::derived::terminal_velocity(
        saltus::forces::drag::DragLaw::SchillerNaumann,
        5e-4,
        2650.0,
        998.2,
        1.0016e-3 / 998.2,
        9.81,
    );
    let t_with = time_to_reach(&vertical_velocity_history(&with), 0.632 * w_t);
    let t_without = time_to_reach(&vertical_velocity_history(&without), 0.632 * w_t);
    let ratio = t_with / t_without;
    let expected_ratio = (2650.0 + 0.5 * 998.2) / 2650.0;
    println!(
        "t_63.2%: {:.4} ms with added mass (anchor 12.9), {:.4} ms without (anchor 10.9), ratio {ratio:.5} (exact {expected_ratio:.5})",
        t_with * 1e3,
        t_without * 1e3
    );
    assert!((t_with / 12.9e-3 - 1.0).abs() < 0.02, "with added mass {t_with}");
    assert!((t_without / 10.9e-3 - 1.0).abs() < 0.02, "without added mass {t_without}");
    assert!((ratio - expected_ratio).abs() < 1e-3, "ratio {ratio} vs {expected_ratio}");
}
