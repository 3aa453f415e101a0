//! Errors against the reference, the verdict "within x %", the Pareto front of error against
//! cost, and its plot.

use super::observe::Observed;
use saltus::saltation::plot::{Anchor, Shape, svg};
use saltus::saltation::raster::Canvas;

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

/// Size of the plot [px].
const WIDTH: f64 = 560.0;
const HEIGHT: f64 = 400.0;

/// A log-log plot of error against cost: every setting a point labelled with its value, the
/// Pareto front joined and ringed. Errors below `floor` (the reference itself) sit on it.
pub fn plot(title: &str, points: &[(String, f64, f64)]) -> Vec<Shape> {
    let (w, h, ml, mr, mt, mb) = (WIDTH, HEIGHT, 64.0, 24.0, 36.0, 48.0);
    let floor: f64 = 1e-6;
    let finite: Vec<&(String, f64, f64)> =
        points.iter().filter(|p| p.1.is_finite() && p.1 > 0.0 && p.2.is_finite()).collect();
    let decade = |v: f64, up: bool| if up { v.log10().ceil() } else { v.log10().floor() };
    let (cx0, cx1) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (x0, mut x1) = if finite.is_empty() { (0.0, 1.0) } else { (decade(cx0, false), decade(cx1, true)) };
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let e_max = finite.iter().map(|p| p.2).fold(1e-3, f64::max);
    let (y0, y1) = (floor.log10(), decade(e_max, true).max(floor.log10() + 1.0));
    let sx = |c: f64| ml + (c.log10() - x0) / (x1 - x0) * (w - ml - mr);
    let sy = |e: f64| h - mb - (e.max(floor).log10() - y0) / (y1 - y0) * (h - mt - mb);
    let text = |x: f64, y: f64, t: String, anchor: Anchor| Shape::Text {
        x,
        y,
        text: t,
        size: 12.0,
        anchor,
        rotate: false,
        fill: "#000000",
    };
    let mut s = vec![Shape::Rect { x: 0.0, y: 0.0, w, h, fill: Some("#ffffff"), stroke: None }];
    s.push(Shape::Text {
        x: w / 2.0,
        y: 20.0,
        text: title.to_string(),
        size: 14.0,
        anchor: Anchor::Middle,
        rotate: false,
        fill: "#000000",
    });
    s.push(Shape::Rect { x: ml, y: mt, w: w - ml - mr, h: h - mt - mb, fill: None, stroke: Some("#000000") });
    for k in (x0 as i32)..=(x1 as i32) {
        s.push(text(sx(10f64.powi(k)), h - mb + 16.0, format!("1e{k}"), Anchor::Middle));
    }
    for k in (y0 as i32)..=(y1 as i32) {
        s.push(text(ml - 6.0, sy(10f64.powi(k)) + 4.0, format!("1e{k}"), Anchor::End));
    }
    s.push(text(w / 2.0, h - 10.0, "wall seconds per simulated second".into(), Anchor::Middle));
    s.push(Shape::Text {
        x: 16.0,
        y: h / 2.0,
        text: "largest relative error (95 % upper bound)".into(),
        size: 12.0,
        anchor: Anchor::Middle,
        rotate: true,
        fill: "#000000",
    });
    let xy: Vec<(f64, f64)> = finite.iter().map(|p| (p.1, p.2)).collect();
    let front = pareto_front(&xy);
    let line: Vec<(f64, f64)> = front.iter().map(|&i| (sx(xy[i].0), sy(xy[i].1))).collect();
    s.push(Shape::Polyline { points: line, stroke: "#d62728", width: 2.0, dashed: false });
    for (i, p) in finite.iter().enumerate() {
        let (x, y) = (sx(p.1), sy(p.2));
        if front.contains(&i) {
            s.push(Shape::Circle { centre: (x, y), r: 7.0, fill: "#d62728" });
        }
        s.push(Shape::Circle { centre: (x, y), r: 4.0, fill: "#1f77b4" });
        s.push(text(x + 8.0, y - 8.0, p.0.clone(), Anchor::Start));
    }
    s.push(Shape::Text {
        x: w - mr - 8.0,
        y: mt + 16.0,
        text: "red: Pareto front".into(),
        size: 12.0,
        anchor: Anchor::End,
        rotate: false,
        fill: "#d62728",
    });
    s
}

/// The plot as SVG text and PNG bytes.
pub fn images(shapes: &[Shape]) -> (String, Vec<u8>) {
    let mut canvas = Canvas::new(WIDTH as usize, HEIGHT as usize);
    for shape in shapes {
        canvas.draw(shape);
    }
    (svg(WIDTH, HEIGHT, shapes), canvas.png())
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
