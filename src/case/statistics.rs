//! The `[statistics]` table: hop statistics and the transport rate during a run; keys,
//! reference rows and checks.

use super::checks::Checks;
use super::domain::DomainSpec;
use super::key::Key;
use crate::bed::GrainSpec;
use serde::Deserialize;

/// The reference rows of `[statistics]`.
#[rustfmt::skip]
pub(super) const KEYS: &[Key] = &[
    Key { name: "`[statistics]`", unit: "", default: "absent = none", allowed: "needs `[contacts]`, periodic x and y, a moving grain", meaning: "hop statistics and transport rate during the run (Saltation statistics)" },
    Key { name: "`statistics.start`", unit: "s", default: "`0`", allowed: "0 to `time.end`", meaning: "hops lifting off before it, and the flux before it, are discarded (start-up)" },
    Key { name: "`statistics.rest_level`", unit: "m", default: "required", allowed: "finite", meaning: "centre height of a grain resting on the bed's top layer" },
    Key { name: "`statistics.bed_top`", unit: "m", default: "required", allowed: "finite", meaning: "height of the tops of the bed's top-layer grains" },
    Key { name: "`statistics.lift_off`", unit: "D", default: "`0.25`", allowed: "0 to 10", meaning: "a flight is a hop once the centre rose this far above its height at lift-off; shorter flights are counted as bounces" },
    Key { name: "`statistics.theta_c_comparison`", unit: "–", default: "`0.03`", allowed: "1e-3 to 1", meaning: "threshold the flume comparison normalises T* with (Sklar & Dietrich 2004)" },
    Key { name: "`statistics.batch`", unit: "s", default: "`0.05`", allowed: "> 0", meaning: "batch length of the transport rate's batch-means standard error" },
    Key { name: "`statistics.moving_speed`", unit: "m/s", default: "`0.1 sqrt(R g D)`", allowed: "> 0", meaning: "a loose grain faster than this counts as moving for the top-view mean velocity (Lajeunesse et al. 2010)" },
];

/// Saltation statistics (`[statistics]`): hops detected from each moving grain's bed contacts
/// and height, and the bedload transport rate, written beside the MCAP file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatisticsSpec {
    /// Start of the statistics [s]: hops that lift off before it and the flux before it are
    /// discarded (the start-up of the flow and of the grains' motion).
    #[serde(default)]
    pub start: f64,
    /// Centre height of a grain resting on the bed's top layer [m].
    pub rest_level: f64,
    /// Height of the tops of the bed's top-layer grains [m].
    pub bed_top: f64,
    /// A flight is a hop once the grain's centre rose this many diameters above its lift-off height.
    #[serde(default = "default_lift_off")]
    pub lift_off: f64,
    /// Critical Shields number the flume comparison normalises with (Sklar & Dietrich 2004: 0.03).
    #[serde(default = "default_comparison_threshold")]
    pub theta_c_comparison: f64,
    /// Length of the batches of the transport rate's batch-means error [s].
    #[serde(default = "default_batch")]
    pub batch: f64,
    /// Speed above which a loose grain counts as moving for the top-view mean velocity [m/s];
    /// absent: a tenth of `sqrt(R g D)` of the scene's grains.
    pub moving_speed: Option<f64>,
}

fn default_lift_off() -> f64 {
    0.25
}
fn default_comparison_threshold() -> f64 {
    crate::saltation::flume::SKLAR_DIETRICH_THRESHOLD
}
fn default_batch() -> f64 {
    0.05
}

/// The `[statistics]` table, with what hops need: contacts, a box periodic in x and y, a moving
/// grain, and a start before the end.
pub(super) fn statistics_checks(
    c: &mut Checks,
    s: Option<&StatisticsSpec>,
    end: f64,
    contacts: bool,
    domain: &DomainSpec,
    grains: &[GrainSpec],
) {
    let Some(s) = s else { return };
    c.non_negative("statistics.start", s.start, "[s]");
    if s.start.is_finite() && s.start >= end {
        c.fail("statistics.start", s.start, &format!("before time.end = {end} s"));
    }
    c.finite("statistics.rest_level", s.rest_level, "[m]");
    c.finite("statistics.bed_top", s.bed_top, "[m]");
    c.within("statistics.lift_off", s.lift_off, 0.0, 10.0, "(grain diameters)");
    c.within("statistics.theta_c_comparison", s.theta_c_comparison, 1e-3, 1.0, "");
    c.positive("statistics.batch", s.batch, "[s]");
    if let Some(v) = s.moving_speed {
        c.positive("statistics.moving_speed", v, "[m/s] (a loose grain faster than this is moving)");
    }
    if !contacts {
        c.fail("statistics", "given without [contacts]", "hops are told from bed contacts: add a [contacts] table");
    }
    if domain.periodic_x.is_none() || domain.periodic_y.is_none() {
        c.fail(
            "statistics",
            "given without domain.periodic_x and domain.periodic_y",
            "a box periodic in x and y (the transport rate is per unit width of that box)",
        );
    }
    if !grains.iter().any(|g| !g.fixed) {
        c.fail("statistics", "given with no moving grain", "at least one grain that is not fixed");
    }
}
