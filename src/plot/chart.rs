//! A chart: two axes (linear or logarithmic) with ticks, grid and labels; measured series with
//! their error bars; reference curves with an optional band; a legend naming every series and
//! curve. Laid out as shapes inside one rectangle of a figure, so charts can stand side by side.

use super::shape::{Anchor, Shape};

/// How an axis maps values to length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Linear,
    /// Decades of equal length; only positive values are drawn.
    Log,
}

/// One axis: its label (with units), its scale and, if fixed, its range.
#[derive(Clone, Debug)]
pub struct Axis {
    pub label: String,
    pub scale: Scale,
    /// Lowest and highest value shown; `None` takes them from the data (rounded outward).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Axis {
        Axis { label: label.into(), scale: Scale::Linear, range: None }
    }

    pub fn log(label: impl Into<String>) -> Axis {
        Axis { label: label.into(), scale: Scale::Log, range: None }
    }

    pub fn range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }
}

/// How a series marks its points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marker {
    /// A filled disc: a measured value.
    Disc,
    /// An open circle: reference data, or a point singled out.
    Ring,
    /// No mark: a line only.
    Nothing,
}

/// One point of a series: `error` is the half-width of its interval in y (0: none), `note` a
/// label written beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub error: f64,
    pub note: Option<String>,
}

/// A named set of points.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<Point>,
    pub joined: bool,
    pub marker: Marker,
    /// `#rrggbb`; `None` takes the next colour of the palette.
    pub colour: Option<&'static str>,
}

impl Series {
    /// Measured values `(x, y, half-width of y's interval)`: discs with error bars.
    pub fn measured(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64, f64)>) -> Series {
        let points = points.into_iter().map(|(x, y, error)| Point { x, y, error, note: None }).collect();
        Series { label: label.into(), points, joined: false, marker: Marker::Disc, colour: None }
    }

    /// A computed profile `(x, y)`: a line without marks.
    pub fn line(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Series {
        let points = points.into_iter().map(|(x, y)| Point { x, y, error: 0.0, note: None }).collect();
        Series { label: label.into(), points, joined: true, marker: Marker::Nothing, colour: None }
    }

    /// Reference data `(x, y)` without a stated interval: open circles.
    pub fn reference(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Series {
        Series { marker: Marker::Ring, joined: false, ..Series::line(label, points) }
    }

    pub fn joined(mut self) -> Series {
        self.joined = true;
        self
    }

    pub fn marker(mut self, marker: Marker) -> Series {
        self.marker = marker;
        self
    }

    pub fn colour(mut self, colour: &'static str) -> Series {
        self.colour = Some(colour);
        self
    }

    /// Labels for the points, in order.
    pub fn notes(mut self, notes: impl IntoIterator<Item = String>) -> Series {
        for (p, n) in self.points.iter_mut().zip(notes) {
            p.note = Some(n);
        }
        self
    }
}

/// A reference relation y(x), drawn across the x range; `band` a factor f shades f^-1 y .. f y.
pub struct Curve<'a> {
    pub label: String,
    pub f: Box<dyn Fn(f64) -> f64 + 'a>,
    pub band: Option<f64>,
}

/// The corner of the plot area the legend sits in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Corner {
    TopLeft,
    TopRight,
    BottomRight,
}

/// A chart, laid out by `shapes`.
pub struct Chart<'a> {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub curves: Vec<Curve<'a>>,
    pub legend: Corner,
}

/// The palette of series, in order.
pub const COLOURS: [&str; 8] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];
/// Reference curves: the first solid, the rest dashed and lighter.
const CURVE_COLOURS: [&str; 3] = ["#444444", "#777777", "#aaaaaa"];
/// Margins of the plot area inside a chart's rectangle [px]: left, right, top, bottom.
const MARGINS: (f64, f64, f64, f64) = (68.0, 16.0, 36.0, 48.0);
/// Samples of a reference curve across the x range.
const SAMPLES: usize = 200;

/// A rectangle of a figure [px]: left, top, width, height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

/// Values along one axis to pixels: `lo..hi` in the scale's coordinate (log10 for a log axis)
/// onto `p0..p1`.
#[derive(Clone, Copy, Debug)]
struct Map {
    scale: Scale,
    lo: f64,
    hi: f64,
    p0: f64,
    p1: f64,
}

impl Map {
    fn coordinate(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log => v.log10(),
        }
    }

    /// The pixel of `v`, held just outside the range when it lies beyond it (so that a point
    /// off the chart shows at its edge rather than over the labels).
    fn px(&self, v: f64) -> f64 {
        let t = ((self.coordinate(v) - self.lo) / (self.hi - self.lo)).clamp(-0.02, 1.02);
        self.p0 + t * (self.p1 - self.p0)
    }

    fn shows(&self, v: f64) -> bool {
        v.is_finite() && (self.scale == Scale::Linear || v > 0.0)
    }
}

/// The smallest of `steps` times a power of ten at or above `v` (> 0).
fn ceiling_in(v: f64, steps: &[f64]) -> f64 {
    let p = 10f64.powf(v.log10().floor());
    steps.iter().map(|m| m * p).find(|c| *c >= v * (1.0 - 1e-12)).unwrap_or(10.0 * p)
}

/// 1, 2 or 5 times a power of ten, at or above `v` (> 0): a tick step.
pub fn nice_ceiling(v: f64) -> f64 {
    ceiling_in(v, &[1.0, 2.0, 5.0, 10.0])
}

/// The top of a linear axis above `v` (> 0): finer than the tick steps so that the data fill
/// most of the height, and always a whole number of the step `ticks` takes for it.
pub fn axis_top(v: f64) -> f64 {
    ceiling_in(v, &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0])
}

/// A tick value without trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{:.6}", if v.abs() < 1e-12 { 0.0 } else { v });
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The range an axis shows for `values`: a fixed range as given; otherwise a linear axis from 0
/// (or a round number below a negative minimum) to a round number above the maximum, a log axis
/// from the decade below the minimum to the decade above the maximum.
fn span(axis: &Axis, values: &[f64]) -> (f64, f64) {
    let shown: Vec<f64> =
        values.iter().copied().filter(|v| v.is_finite() && (axis.scale == Scale::Linear || *v > 0.0)).collect();
    let (min, max) = shown.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    match (axis.scale, axis.range) {
        (Scale::Linear, Some(r)) => r,
        (Scale::Log, Some((lo, hi))) => (lo.log10(), hi.log10()),
        (Scale::Linear, None) if shown.is_empty() => (0.0, 1.0),
        (Scale::Linear, None) => {
            let lo = if min >= 0.0 { 0.0 } else { -axis_top(-min) };
            let hi = if max > 0.0 { axis_top(max) } else { 0.0 };
            if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
        }
        (Scale::Log, None) if shown.is_empty() => (0.0, 1.0),
        (Scale::Log, None) => {
            let (lo, hi) = (min.log10().floor(), max.log10().ceil());
            if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
        }
    }
}

/// Tick values of an axis over `lo..hi` (in its coordinate): multiples of a round step giving
/// about five ticks on a linear axis, each decade (or every second or third) on a log axis.
fn ticks(scale: Scale, lo: f64, hi: f64) -> Vec<(f64, String)> {
    match scale {
        Scale::Linear => {
            let step = nice_ceiling((hi - lo) / 6.0);
            let first = (lo / step - 1e-9).ceil() as i64;
            let last = (hi / step + 1e-9).floor() as i64;
            (first..=last).map(|k| k as f64 * step).map(|v| (v, trim(v))).collect()
        }
        Scale::Log => {
            let (a, b) = (lo.ceil() as i32, hi.floor() as i32);
            let every = ((b - a) / 7 + 1).max(1) as usize;
            (a..=b)
                .step_by(every)
                .map(|k| {
                    let v = 10f64.powi(k);
                    (v, if (-3..=4).contains(&k) { trim(v) } else { format!("1e{k}") })
                })
                .collect()
        }
    }
}

fn text(x: f64, y: f64, t: impl Into<String>, size: f64, anchor: Anchor, fill: &'static str) -> Shape {
    Shape::Text { x, y, text: t.into(), size, anchor, rotate: false, fill }
}

/// The width a label takes at `size` px, estimated (the legend box is sized by it).
fn text_width(t: &str, size: f64) -> f64 {
    0.56 * size * t.chars().count() as f64
}

impl<'a> Chart<'a> {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Chart<'a> {
        Chart { title: title.into(), x, y, series: Vec::new(), curves: Vec::new(), legend: Corner::TopLeft }
    }

    pub fn with(mut self, series: Series) -> Chart<'a> {
        self.series.push(series);
        self
    }

    pub fn curve(mut self, label: impl Into<String>, f: impl Fn(f64) -> f64 + 'a, band: Option<f64>) -> Chart<'a> {
        self.curves.push(Curve { label: label.into(), f: Box::new(f), band });
        self
    }

    pub fn legend(mut self, corner: Corner) -> Chart<'a> {
        self.legend = corner;
        self
    }

    fn colour(&self, i: usize) -> &'static str {
        self.series[i].colour.unwrap_or(COLOURS[i % COLOURS.len()])
    }

    /// The x and y maps onto the plot area of `frame`.
    fn maps(&self, frame: Frame) -> (Map, Map) {
        let (ml, mr, mt, mb) = MARGINS;
        let xs: Vec<f64> = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.x)).collect();
        let (x_lo, x_hi) = span(&self.x, &xs);
        let x = Map { scale: self.x.scale, lo: x_lo, hi: x_hi, p0: frame.x + ml, p1: frame.x + frame.w - mr };
        let mut ys: Vec<f64> = Vec::new();
        for p in self.series.iter().flat_map(|s| &s.points) {
            let e = if p.error.is_finite() { p.error.max(0.0) } else { 0.0 };
            ys.extend([p.y - e, p.y + e]);
        }
        for c in &self.curves {
            for k in 0..=SAMPLES {
                let v = (c.f)(self.sample(&x, k));
                ys.push(v);
                if let Some(b) = c.band {
                    ys.extend([v * b, v / b]);
                }
            }
        }
        let (y_lo, y_hi) = span(&self.y, &ys);
        let y = Map { scale: self.y.scale, lo: y_lo, hi: y_hi, p0: frame.y + frame.h - mb, p1: frame.y + mt };
        (x, y)
    }

    /// The `k`-th of the curve samples across the x range.
    fn sample(&self, x: &Map, k: usize) -> f64 {
        let t = x.lo + (x.hi - x.lo) * k as f64 / SAMPLES as f64;
        match x.scale {
            Scale::Linear => t,
            Scale::Log => 10f64.powf(t),
        }
    }

    /// The chart's drawing inside `frame`.
    pub fn shapes(&self, frame: Frame) -> Vec<Shape> {
        let (ml, mr, mt, mb) = MARGINS;
        let (x, y) = self.maps(frame);
        let (left, right, top, bottom) = (frame.x + ml, frame.x + frame.w - mr, frame.y + mt, frame.y + frame.h - mb);
        let mut s =
            vec![text(frame.x + frame.w / 2.0, frame.y + 20.0, self.title.clone(), 14.0, Anchor::Middle, "#000000")];
        let x_ticks = ticks(x.scale, x.lo, x.hi);
        let y_ticks = ticks(y.scale, y.lo, y.hi);
        for (v, _) in &x_ticks {
            s.push(Shape::Line { a: (x.px(*v), top), b: (x.px(*v), bottom), stroke: "#e8e8e8" });
        }
        for (v, _) in &y_ticks {
            s.push(Shape::Line { a: (left, y.px(*v)), b: (right, y.px(*v)), stroke: "#e8e8e8" });
        }
        for (i, c) in self.curves.iter().enumerate() {
            let samples: Vec<(f64, f64)> = (0..=SAMPLES)
                .map(|k| self.sample(&x, k))
                .map(|v| (v, (c.f)(v)))
                .filter(|(a, b)| x.shows(*a) && y.shows(*b))
                .collect();
            if let Some(band) = c.band {
                let mut points: Vec<(f64, f64)> = samples.iter().map(|(a, b)| (x.px(*a), y.px(b * band))).collect();
                points.extend(samples.iter().rev().map(|(a, b)| (x.px(*a), y.px(b / band))));
                s.push(Shape::Polygon { points, fill: "#e0e0e0" });
            }
            let points = samples.iter().map(|(a, b)| (x.px(*a), y.px(*b))).collect();
            s.push(Shape::Polyline { points, stroke: curve_colour(i), width: 2.0, dashed: i > 0 });
        }
        for (i, series) in self.series.iter().enumerate() {
            let c = self.colour(i);
            let shown: Vec<&Point> = series.points.iter().filter(|p| x.shows(p.x) && y.shows(p.y)).collect();
            if series.joined && shown.len() > 1 {
                let points = shown.iter().map(|p| (x.px(p.x), y.px(p.y))).collect();
                s.push(Shape::Polyline { points, stroke: c, width: 2.0, dashed: false });
            }
            for p in &shown {
                let (px, py) = (x.px(p.x), y.px(p.y));
                if p.error.is_finite() && p.error > 0.0 {
                    let low = if y.scale == Scale::Log && p.y - p.error <= 0.0 { bottom } else { y.px(p.y - p.error) };
                    let high = y.px(p.y + p.error);
                    s.push(Shape::Line { a: (px, low), b: (px, high), stroke: c });
                    for end in [low, high] {
                        s.push(Shape::Line { a: (px - 3.0, end), b: (px + 3.0, end), stroke: c });
                    }
                }
                s.extend(mark(series.marker, (px, py), c));
                if let Some(note) = &p.note {
                    s.push(text(px + 8.0, py - 8.0, note.clone(), 11.0, Anchor::Start, "#333333"));
                }
            }
        }
        s.push(Shape::Rect { x: left, y: top, w: right - left, h: bottom - top, fill: None, stroke: Some("#000000") });
        for (v, label) in &x_ticks {
            s.push(text(x.px(*v), bottom + 16.0, label.clone(), 12.0, Anchor::Middle, "#000000"));
        }
        for (v, label) in &y_ticks {
            s.push(text(left - 6.0, y.px(*v) + 4.0, label.clone(), 12.0, Anchor::End, "#000000"));
        }
        s.push(text(
            (left + right) / 2.0,
            frame.y + frame.h - 10.0,
            self.x.label.clone(),
            12.0,
            Anchor::Middle,
            "#000000",
        ));
        s.push(Shape::Text {
            x: frame.x + 16.0,
            y: (top + bottom) / 2.0,
            text: self.y.label.clone(),
            size: 12.0,
            anchor: Anchor::Middle,
            rotate: true,
            fill: "#000000",
        });
        s.extend(self.legend_shapes(left, right, top, bottom));
        s
    }

    /// The legend: one row per curve (its line, and its band's factor) and per series (its mark,
    /// or its line where it has none).
    fn legend_shapes(&self, left: f64, right: f64, top: f64, bottom: f64) -> Vec<Shape> {
        let mut rows: Vec<(String, Key)> = Vec::new();
        for (i, c) in self.curves.iter().enumerate() {
            let label = match c.band {
                Some(b) => format!("{} (shaded: factor {})", c.label, trim(b)),
                None => c.label.clone(),
            };
            rows.push((label, Key::Line(curve_colour(i), i > 0)));
        }
        for (i, series) in self.series.iter().enumerate() {
            let key = match series.marker {
                Marker::Nothing => Key::Line(self.colour(i), false),
                m => Key::Mark(m, self.colour(i)),
            };
            rows.push((series.label.clone(), key));
        }
        if rows.is_empty() {
            return Vec::new();
        }
        let (row, pad, size, sample) = (16.0, 6.0, 12.0, 18.0);
        let w = sample + 3.0 * pad + rows.iter().map(|(l, _)| text_width(l, size)).fold(0.0, f64::max);
        let h = row * rows.len() as f64 + pad;
        let (x0, y0) = match self.legend {
            Corner::TopLeft => (left + 8.0, top + 8.0),
            Corner::TopRight => (right - 8.0 - w, top + 8.0),
            Corner::BottomRight => (right - 8.0 - w, bottom - 8.0 - h),
        };
        let mut s = vec![Shape::Rect { x: x0, y: y0, w, h, fill: Some("#ffffff"), stroke: Some("#bbbbbb") }];
        for (k, (label, key)) in rows.into_iter().enumerate() {
            let (mx, my) = (x0 + pad, y0 + pad + row * k as f64 + 6.0);
            s.extend(match key {
                Key::Line(stroke, dashed) => {
                    Some(Shape::Polyline { points: vec![(mx, my), (mx + sample, my)], stroke, width: 2.0, dashed })
                }
                Key::Mark(m, c) => mark(m, (mx + sample / 2.0, my), c),
            });
            s.push(text(mx + sample + pad, my + 4.0, label, size, Anchor::Start, "#000000"));
        }
        s
    }
}

/// What a legend row shows before its label.
enum Key {
    /// A line sample: its colour and whether it is dashed.
    Line(&'static str, bool),
    Mark(Marker, &'static str),
}

/// A series' mark at `centre` [px], where it has one.
fn mark(marker: Marker, centre: (f64, f64), colour: &'static str) -> Option<Shape> {
    match marker {
        Marker::Disc => Some(Shape::Circle { centre, r: 4.0, fill: colour }),
        Marker::Ring => Some(Shape::Ring { centre, r: 5.0, stroke: colour }),
        Marker::Nothing => None,
    }
}

/// The `i`-th reference curve's colour.
fn curve_colour(i: usize) -> &'static str {
    CURVE_COLOURS[i.min(CURVE_COLOURS.len() - 1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAME: Frame = Frame { x: 0.0, y: 0.0, w: 560.0, h: 400.0 };

    fn texts(shapes: &[Shape]) -> Vec<String> {
        shapes.iter().filter_map(|s| if let Shape::Text { text, .. } = s { Some(text.clone()) } else { None }).collect()
    }

    #[test]
    fn axis_tops_are_round_numbers_at_or_above_the_data_and_whole_steps() {
        assert_eq!(nice_ceiling(3.2), 5.0);
        assert_eq!(nice_ceiling(10.0), 10.0);
        assert_eq!(nice_ceiling(0.011), 0.02);
        assert_eq!(axis_top(66.0), 80.0);
        assert_eq!(axis_top(3.2), 4.0);
        for top in [1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0] {
            let last = ticks(Scale::Linear, 0.0, top).last().unwrap().0;
            assert!((last - top).abs() < 1e-12, "the top {top} is a tick (last {last})");
        }
    }

    #[test]
    fn a_log_axis_gives_each_decade_the_same_length() {
        let chart = Chart::new("t", Axis::log("x"), Axis::log("y"))
            .with(Series::measured("s", [(1.0, 1e-3, 0.0), (1e3, 1.0, 0.0)]));
        let (x, y) = chart.maps(FRAME);
        let (a, b, c) = (x.px(1.0), x.px(10.0), x.px(100.0));
        assert!(((b - a) - (c - b)).abs() < 1e-9 && b > a);
        assert!((x.lo, x.hi, y.lo, y.hi) == (0.0, 3.0, -3.0, 0.0), "{x:?} {y:?}");
        let labels: Vec<String> = ticks(Scale::Log, x.lo, x.hi).into_iter().map(|t| t.1).collect();
        assert_eq!(labels, ["1", "10", "100", "1000"]);
    }

    #[test]
    fn linear_ticks_are_round_steps_inside_the_range() {
        let t: Vec<f64> = ticks(Scale::Linear, 0.0, 4.0).into_iter().map(|t| t.0).collect();
        assert_eq!(t, [0.0, 1.0, 2.0, 3.0, 4.0]);
        let t: Vec<String> = ticks(Scale::Linear, 0.0, 0.2).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["0", "0.05", "0.1", "0.15", "0.2"]);
    }

    #[test]
    fn an_error_bar_spans_the_points_interval_on_the_axis() {
        let chart = Chart::new("t", Axis::linear("x").range(0.0, 2.0), Axis::linear("y").range(0.0, 10.0))
            .with(Series::measured("s", [(1.0, 5.0, 2.0)]));
        let (_, y) = chart.maps(FRAME);
        let shapes = chart.shapes(FRAME);
        let bar = shapes.iter().find_map(|s| match s {
            Shape::Line { a, b, .. } if a.0 == b.0 && a.1 != b.1 && (a.1 - y.px(3.0)).abs() < 1e-9 => Some(b.1),
            _ => None,
        });
        assert_eq!(bar, Some(y.px(7.0)), "a vertical line from y - e to y + e");
    }

    #[test]
    fn the_legend_names_every_series_and_curve() {
        let chart = Chart::new("t", Axis::linear("x [m]"), Axis::linear("y [s]"))
            .with(Series::measured("ours", [(1.0, 1.0, 0.1)]))
            .with(Series::reference("theirs", [(2.0, 2.0)]))
            .curve("a fit", |x| x, Some(2.0));
        let t = texts(&chart.shapes(FRAME));
        for label in ["ours", "theirs", "a fit (shaded: factor 2)", "x [m]", "y [s]", "t"] {
            assert!(t.iter().any(|s| s == label), "{label} missing from {t:?}");
        }
    }

    #[test]
    fn points_off_a_log_axis_are_left_out_not_drawn_at_the_edge() {
        let chart = Chart::new("t", Axis::log("x"), Axis::linear("y"))
            .with(Series::measured("s", [(0.0, 1.0, 0.0), (-1.0, 1.0, 0.0), (10.0, 1.0, 0.0)]));
        let discs = chart.shapes(FRAME).iter().filter(|s| matches!(s, Shape::Circle { .. })).count();
        assert_eq!(discs, 1 + 1, "one point and its legend mark");
    }
}
