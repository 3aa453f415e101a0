//! A minimal log-log line plot as SVG, so benchmarks can draw their tables without a plotting
//! dependency.
#![allow(dead_code)]

/// One line of a plot: a label and its (x, y) points, both positive.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

const COLOURS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];

/// Log-log panels side by side, each `(title, x label, y label, series)`.
pub fn loglog_panels(panels: &[(&str, &str, &str, Vec<Series>)]) -> String {
    let (w, h, m) = (420.0, 320.0, 60.0);
    let mut svg = format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{h}' font-family='sans-serif' font-size='11'>\n",
        w * panels.len() as f64
    );
    for (p, (title, xl, yl, series)) in panels.iter().enumerate() {
        let ox = w * p as f64;
        let pts: Vec<(f64, f64)> =
            series.iter().flat_map(|s| s.points.iter().copied()).filter(|(x, y)| *x > 0.0 && *y > 0.0).collect();
        if pts.is_empty() {
            continue;
        }
        let lx = |v: f64| v.log10();
        let (x0, x1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), (x, _)| (a.min(lx(*x)), b.max(lx(*x))));
        let (y0, y1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), (_, y)| (a.min(lx(*y)), b.max(lx(*y))));
        let (x0, x1, y0, y1) =
            (x0.floor(), x1.ceil().max(x0.floor() + 1.0), y0.floor(), y1.ceil().max(y0.floor() + 1.0));
        let sx = |v: f64| ox + m + (lx(v) - x0) / (x1 - x0) * (w - 1.6 * m);
        let sy = |v: f64| h - m + (lx(v) - y0) / (y1 - y0) * -(h - 1.8 * m);
        svg += &format!("<text x='{}' y='18' text-anchor='middle' font-size='13'>{title}</text>\n", ox + w / 2.0);
        svg += &format!(
            "<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='black'/>\n",
            ox + m,
            0.8 * m,
            w - 1.6 * m,
            h - 1.8 * m
        );
        for d in x0 as i32..=x1 as i32 {
            let x = sx(10f64.powi(d));
            svg += &format!("<text x='{x}' y='{}' text-anchor='middle'>1e{d}</text>\n", h - m + 15.0);
        }
        for d in y0 as i32..=y1 as i32 {
            let y = sy(10f64.powi(d));
            svg += &format!("<text x='{}' y='{}' text-anchor='end'>1e{d}</text>\n", ox + m - 4.0, y + 4.0);
        }
        svg += &format!("<text x='{}' y='{}' text-anchor='middle'>{xl}</text>\n", ox + w / 2.0, h - 15.0);
        svg += &format!(
            "<text x='{}' y='{}' text-anchor='middle' transform='rotate(-90 {} {})'>{yl}</text>\n",
            ox + 14.0,
            h / 2.0,
            ox + 14.0,
            h / 2.0
        );
        for (i, s) in series.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            let path: Vec<String> = s
                .points
                .iter()
                .filter(|(x, y)| *x > 0.0 && *y > 0.0)
                .map(|(x, y)| format!("{:.1},{:.1}", sx(*x), sy(*y)))
                .collect();
            svg += &format!("<polyline points='{}' fill='none' stroke='{c}' stroke-width='2'/>\n", path.join(" "));
            svg += &format!(
                "<text x='{}' y='{}' fill='{c}'>{}</text>\n",
                ox + m + 8.0,
                0.8 * m + 14.0 + 13.0 * i as f64,
                s.label
            );
        }
    }
    svg + "</svg>\n"
}
