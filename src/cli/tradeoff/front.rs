//! Errors against the reference, the verdict "within x %", the Pareto front of error against
//! cost, and its plot.

use super::observe::Observed;
use saltus::plot::{Axis, Chart, Corner, Figure, Series};

/// One observable of one setting against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Error {
    /// |value / reference - 1|.
    pub relative: f64,
    /// Half width of the 95 % interval of that error: both runs' intervals in quadrature,
    /// relative to the reference.
    pub half_width: f64,
}

impl Error {
    pub fn of(ours: Observed, reference: Observed) -> Error {
        // The reference's own run (a deterministic repeat) has no error and no interval.
        if ours == reference {
            return Error { relative: 0.0, half_width: 0.0 };
        }
        let r = reference.value.abs().max(f64::MIN_POSITIVE);
        Error {
            relative: (ours.value - reference.value).abs() / r,
            half_width: ours.half_width.hypot(reference.half_width) / r,
        }
    }

    /// Whether the error is within `tolerance` (a fraction) with 95 % confidence.
    pub fn within(&self, tolerance: f64) -> bool {
        self.relative + self.half_width <= tolerance
    }

    /// The error's upper 95 % bound.
    pub fn upper(&self) -> f64 {
        self.relative + self.half_width
    }
}

/// Indices of the points (cost, error) that no other point beats in both (cheaper or as cheap
/// and at least as accurate, one of them strictly), in increasing cost.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            let (c, e) = points[i];
            !points.iter().any(|&(c2, e2)| c2 <= c && e2 <= e && (c2 < c || e2 < e))
        })
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    front
}

/// Errors at or below this sit on the chart's floor (the reference run itself has none).
const FLOOR: f64 = 1e-6;

/// A log-log chart of error against cost: every setting `(label, cost, error)` a point with its
/// 95 % interval, labelled with its value; the Pareto front (by the interval's upper bound)
/// joined and ringed.
pub fn plot(title: &str, points: &[(String, f64, Error)]) -> Figure {
    let finite: Vec<&(String, f64, Error)> =
        points.iter().filter(|p| p.1.is_finite() && p.1 > 0.0 && p.2.upper().is_finite()).collect();
    let top = finite.iter().map(|p| p.2.upper()).fold(1e-3, f64::max);
    let y_top = 10f64.powf(top.log10().ceil()).max(10.0 * FLOOR);
    let xy: Vec<(f64, f64)> = finite.iter().map(|p| (p.1, p.2.upper())).collect();
    let front = pareto_front(&xy);
    let settings = Series::measured(
        "setting (its value beside it)",
        finite.iter().map(|p| (p.1, p.2.relative.max(FLOOR), p.2.half_width)),
    )
    .colour("#1f77b4")
    .notes(finite.iter().map(|p| p.0.clone()));
    let ringed =
        Series::reference("Pareto front (95 % upper bound)", front.iter().map(|&i| (xy[i].0, xy[i].1.max(FLOOR))))
            .joined()
            .colour("#d62728");
    let chart = Chart::new(
        title,
        Axis::log("wall seconds per simulated second"),
        Axis::log("largest relative error (bar: 95 % interval)").range(FLOOR, y_top),
    )
    .with(settings)
    .with(ringed)
    .legend(Corner::TopRight);
    Figure::of(&chart)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_keeps_only_the_undominated_settings_in_cost_order() {
        // (cost, error): 2 is beaten by 1 (cheaper and better); 3 is the cheapest.
        let p = [(10.0, 1e-4), (2.0, 1e-2), (3.0, 2e-2), (1.0, 5e-2), (20.0, 1e-4)];
        assert_eq!(pareto_front(&p), vec![3, 1, 0]);
    }

    #[test]
    fn within_needs_the_whole_interval_inside_the_tolerance() {
        let e = Error::of(Observed { value: 1.004, half_width: 0.004 }, Observed { value: 1.0, half_width: 0.003 });
        assert!((e.relative - 0.004).abs() < 1e-12 && (e.half_width - 0.005).abs() < 1e-12);
        assert!(!e.within(0.005) && e.within(0.01));
        let same = Observed { value: 2.0, half_width: 0.3 };
        assert!(Error::of(same, same).within(0.0), "a setting that is the reference run");
    }
}
