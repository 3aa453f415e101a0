//! `saltus report`: saltation summaries against the flume record, as a Markdown table and SVG
//! plots. Hop heights, lengths and velocities are set against the Sklar & Dietrich (2004) fits
//! and their factor-2 band at the stage their threshold (theta_c = 0.03) gives; the transport
//! rate against Meyer-Peter & Müller and Wong & Parker at the run's Shields number.

use super::flume::{SklarDietrich, lajeunesse_velocity, meyer_peter_muller, wong_parker};
use super::plot::{Anchor, Shape};
use super::raster::Canvas;
use super::summary::{Stat, Summary};

/// The series a summary belongs to in the plots: its case name without the stage token
/// (`saltation_loglaw_hex_t2_nolift` -> `saltation_loglaw_hex_nolift`).
pub fn series_of(case: &str) -> String {
    let keep: Vec<&str> = case
        .split('_')
        .filter(|t| !(t.starts_with('t') && t[1..].chars().next().is_some_and(|c| c.is_ascii_digit())))
        .collect();
    keep.join("_")
}

fn cell(s: &Stat) -> String {
    if s.count == 0 { "–".into() } else { format!("{:.3} ± {:.3}", s.mean, s.std_error) }
}

fn cell_small(s: &Stat) -> String {
    if s.mean.is_finite() { format!("{:.4} ± {:.1e}", s.mean, s.std_error) } else { "–".into() }
}

fn ratio(ours: f64, fit: f64) -> String {
    if fit > 0.0 && ours.is_finite() { format!("{:.2}", ours / fit) } else { "–".into() }
}

/// The Markdown report of `runs`.
pub fn markdown(runs: &[Summary]) -> String {
    let mut md = String::from("# Saltation against the flume record\n\n");
    md += "Hop heights and lengths in grain diameters, velocities in sqrt(R g D), q* = q_s / sqrt(R g D^3); \
           mean ± standard error of the mean. T*_SW uses the Soulsby–Whitehouse threshold of the grains; \
           the Sklar & Dietrich (2004) fits are taken at T*_SD, the stage with the threshold their \
           compilation used (theta_c = 0.03), and `ratio` is ours over the fit (their data scatter by \
           about a factor 2). Hs (centroid) is the highest centre above the resting centre level; \
           Hs (bottom) the highest bottom above the tops of the bed grains. q* is compared with \
           Meyer-Peter & Müller (1948) and Wong & Parker (2006) at the run's theta.\n\n";
    md += "| case | theta | T*_SW | T*_SD | hops | Hs/D centroid | Hs/D bottom | S&D Hs/D | ratio | Ls/D | S&D Ls/D | ratio | Up | S&D Up | ratio | q* | MPM | W&P |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in runs {
        let theta = r.shields.unwrap_or(f64::NAN);
        let t_sd = r.transport_stage_comparison.unwrap_or(f64::NAN);
        let fit = SklarDietrich::at(t_sd);
        md += &format!(
            "| {} | {:.4} | {:.2} | {:.2} | {} | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.4} | {:.4} |\n",
            r.scene.case,
            theta,
            r.transport_stage.unwrap_or(f64::NAN),
            t_sd,
            r.hops,
            cell(&r.height_centroid),
            cell(&r.height_bottom),
            fit.height,
            ratio(r.height_centroid.mean, fit.height),
            cell(&r.length),
            fit.length,
            ratio(r.length.mean, fit.length),
            cell(&r.velocity),
            fit.velocity,
            ratio(r.velocity.mean, fit.velocity),
            cell_small(&r.einstein_number),
            meyer_peter_muller(theta),
            wong_parker(theta),
        );
    }
    md += "\n| case | moving / fixed grains | averaged over [s] | bounces | take-off angle [deg] | impact angle [deg] | hop duration [s] | q_s (flux) [m²/s] | q_s (face) [m²/s] | run time [s] |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for r in runs {
        md += &format!(
            "| {} | {} / {} | {:.3} | {} | {} | {} | {} | {:.3e} | {:.3e} | {:.0} |\n",
            r.scene.case,
            r.scene.moving_grains,
            r.scene.fixed_grains,
            r.averaged_time,
            r.bounces,
            cell(&r.takeoff_angle),
            cell(&r.impact_angle),
            cell(&r.duration),
            r.transport_rate,
            r.transport_rate_through_face,
            r.run_seconds
        );
    }
    let top_view: Vec<_> = runs.iter().filter_map(|r| r.moving_velocity.map(|m| (r, m))).collect();
    if !top_view.is_empty() {
        md += "\nMoving grains seen from above: the mean streamwise velocity of every loose grain faster than \
               the threshold, at every instant, rolling and hopping alike (batch-means error), against \
               Lajeunesse, Malverti & Charru (2010: 1.15–5.5 mm grains over mobile beds in water) \
               `u_s = 4.4 (u* - u*_c)`, taken with the Soulsby–Whitehouse threshold; a regime apart from \
               0.5 mm sand, so a reference, not a target.\n\n";
        md += "| case | threshold [m/s] | u_s | Lajeunesse et al. | ratio |\n";
        md += "|---|---|---|---|---|\n";
        for (r, m) in top_view {
            let l = r.lajeunesse.unwrap_or(f64::NAN);
            md += &format!(
                "| {} | {:.4} | {} | {:.3} | {} |\n",
                r.scene.case,
                r.moving_speed.unwrap_or(f64::NAN),
                cell(&m),
                l,
                ratio(m.mean, l)
            );
        }
    }
    let resolved: Vec<_> = runs.iter().filter_map(|r| r.near_bed_flow.as_ref().map(|n| (r, n))).collect();
    if !resolved.is_empty() {
        md += "\nNear-bed flow of the resolved runs: the mean velocity against the rough-wall log law the \
               log-law flavour prescribes (ks = 2.5 D, zero plane D/4 below the bed top), over the levels \
               from 1 D above the zero plane to a fifth of the depth; and the log law fitted to those levels.\n\n";
        md += "| case | levels | heights above zero plane [mm] | rms deviation | largest | fitted u*/u* | fitted ks/D |\n";
        md += "|---|---|---|---|---|---|---|\n";
        for (r, n) in resolved {
            md += &format!(
                "| {} | {} | {:.2}–{:.2} | {:.1} % | {:+.1} % | {:.2} | {:.2} |\n",
                r.scene.case,
                n.levels,
                1e3 * n.range[0],
                1e3 * n.range[1],
                100.0 * n.rms_deviation,
                100.0 * n.max_deviation,
                n.fitted_friction_velocity / n.friction_velocity,
                n.fitted_roughness / r.scene.diameter,
            );
        }
    }
    md
}

const COLOURS: [&str; 8] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];

/// One observable against one abscissa, with a reference curve drawn with its factor-2 band.
pub struct Panel<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// (series name, x, mean, standard error).
    pub points: Vec<(String, f64, f64, f64)>,
    /// Reference curves: (label, function of x, whether to shade a factor-2 band around it).
    pub curves: Vec<(&'a str, Box<dyn Fn(f64) -> f64 + 'a>, bool)>,
    pub x_range: (f64, f64),
}

/// Size of a plot [px].
const WIDTH: f64 = 560.0;
const HEIGHT: f64 = 400.0;

/// The drawing of a linear-axes plot of `panel`, in pixels of a `WIDTH` x `HEIGHT` image.
pub fn shapes(panel: &Panel) -> Vec<Shape> {
    let (w, h, ml, mr, mt, mb) = (WIDTH, HEIGHT, 64.0, 16.0, 36.0, 48.0);
    let (x0, x1) = panel.x_range;
    let xs: Vec<f64> = (0..=100).map(|k| x0 + (x1 - x0) * k as f64 / 100.0).collect();
    let mut y1: f64 = 0.0;
    for (_, _, m, e) in &panel.points {
        if m.is_finite() {
            y1 = y1.max(m + e.max(0.0));
        }
    }
    for (_, f, band) in &panel.curves {
        for &x in &xs {
            y1 = y1.max(f(x) * if *band { 2.0 } else { 1.0 });
        }
    }
    let y1 = nice_ceiling(y1.max(1e-12));
    let sx = |x: f64| ml + (x - x0) / (x1 - x0) * (w - ml - mr);
    let sy = |y: f64| h - mb - (y / y1).clamp(-0.02, 1.02) * (h - mt - mb);
    let text = |x: f64, y: f64, t: String, size: f64, anchor: Anchor, fill: &'static str| Shape::Text {
        x,
        y,
        text: t,
        size,
        anchor,
        rotate: false,
        fill,
    };
    let mut s = vec![Shape::Rect { x: 0.0, y: 0.0, w, h, fill: Some("#ffffff"), stroke: None }];
    s.push(text(w / 2.0, 20.0, panel.title.to_string(), 14.0, Anchor::Middle, "#000000"));
    for (i, (label, f, band)) in panel.curves.iter().enumerate() {
        let c = if i == 0 { "#444444" } else { "#999999" };
        if *band {
            let mut points: Vec<(f64, f64)> = xs.iter().map(|&x| (sx(x), sy(2.0 * f(x)))).collect();
            points.extend(xs.iter().rev().map(|&x| (sx(x), sy(0.5 * f(x)))));
            s.push(Shape::Polygon { points, fill: "#dddddd" });
        }
        let points = xs.iter().map(|&x| (sx(x), sy(f(x)))).collect();
        s.push(Shape::Polyline { points, stroke: c, width: 2.0, dashed: i > 0 });
        let label = format!("{label}{}", if *band { " (shaded: factor 2)" } else { "" });
        s.push(text(ml + 8.0, mt + 16.0 + 14.0 * i as f64, label, 12.0, Anchor::Start, c));
    }
    s.push(Shape::Rect { x: ml, y: mt, w: w - ml - mr, h: h - mt - mb, fill: None, stroke: Some("#000000") });
    for k in 0..=5 {
        let (x, y) = (x0 + (x1 - x0) * k as f64 / 5.0, y1 * k as f64 / 5.0);
        s.push(text(sx(x), h - mb + 16.0, trim(x), 12.0, Anchor::Middle, "#000000"));
        s.push(text(ml - 6.0, sy(y) + 4.0, trim(y), 12.0, Anchor::End, "#000000"));
    }
    s.push(text(w / 2.0, h - 10.0, panel.x_label.to_string(), 12.0, Anchor::Middle, "#000000"));
    s.push(Shape::Text {
        x: 16.0,
        y: h / 2.0,
        text: panel.y_label.to_string(),
        size: 12.0,
        anchor: Anchor::Middle,
        rotate: true,
        fill: "#000000",
    });
    let mut names: Vec<&String> = panel.points.iter().map(|p| &p.0).collect();
    names.sort();
    names.dedup();
    for (name, x, m, e) in &panel.points {
        if !m.is_finite() {
            continue;
        }
        let c = COLOURS[names.iter().position(|n| *n == name).unwrap_or(0) % COLOURS.len()];
        let e = if e.is_finite() { *e } else { 0.0 };
        s.push(Shape::Line { a: (sx(*x), sy(m - e)), b: (sx(*x), sy(m + e)), stroke: c });
        s.push(Shape::Circle { centre: (sx(*x), sy(*m)), r: 4.0, fill: c });
    }
    for (i, name) in names.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let y = h - mb - 10.0 - 14.0 * (names.len() - 1 - i) as f64;
        // The marker after the name: its place does not depend on how wide the font sets it.
        s.push(text(w - mr - 20.0, y, name.to_string(), 12.0, Anchor::End, c));
        s.push(Shape::Circle { centre: (w - mr - 10.0, y - 4.0), r: 4.0, fill: c });
    }
    s
}

/// A linear-axes SVG plot of `panel`.
pub fn svg(panel: &Panel) -> String {
    super::plot::svg(WIDTH, HEIGHT, &shapes(panel))
}

/// A plot's drawing as PNG bytes.
fn png(shapes: &[Shape]) -> Vec<u8> {
    let mut canvas = Canvas::new(WIDTH as usize, HEIGHT as usize);
    for shape in shapes {
        canvas.draw(shape);
    }
    canvas.png()
}

/// 1, 2 or 5 times a power of ten, at or above `y`.
fn nice_ceiling(y: f64) -> f64 {
    let p = 10f64.powf(y.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|v| *v >= y * (1.0 - 1e-12)).unwrap_or(10.0 * p)
}

fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The four plots of a report: (file stem, SVG, PNG).
pub fn plots(runs: &[Summary]) -> Vec<(&'static str, String, Vec<u8>)> {
    let stage = |r: &Summary| r.transport_stage_comparison.unwrap_or(f64::NAN);
    let x_max = runs.iter().map(stage).filter(|t| t.is_finite()).fold(4.0, f64::max).ceil();
    let pts = |f: &dyn Fn(&Summary) -> Stat| {
        runs.iter().map(|r| (series_of(&r.scene.case), stage(r), f(r).mean, f(r).std_error)).collect()
    };
    let hop = |title, y_label, points, fit: Box<dyn Fn(f64) -> f64>| Panel {
        title,
        x_label: "transport stage T* (theta_c = 0.03)",
        y_label,
        points,
        curves: vec![("Sklar & Dietrich (2004)", fit, true)],
        x_range: (0.0, x_max),
    };
    let theta_max = runs.iter().filter_map(|r| r.shields).fold(0.16, f64::max);
    let q = Panel {
        title: "Bedload transport rate",
        x_label: "Shields number theta",
        y_label: "q* = q_s / sqrt(R g D^3)",
        points: runs
            .iter()
            .map(|r| {
                (
                    series_of(&r.scene.case),
                    r.shields.unwrap_or(f64::NAN),
                    r.einstein_number.mean,
                    r.einstein_number.std_error,
                )
            })
            .collect(),
        curves: vec![
            ("Meyer-Peter & Müller (1948)", Box::new(meyer_peter_muller), true),
            ("Wong & Parker (2006)", Box::new(wong_parker), false),
        ],
        x_range: (0.0, (theta_max * 20.0).ceil() / 20.0),
    };
    let mut panels = vec![
        (
            "height",
            hop(
                "Saltation height (centroid above resting level)",
                "Hs / D",
                pts(&|r| r.height_centroid),
                Box::new(|t| SklarDietrich::at(t).height),
            ),
        ),
        ("length", hop("Saltation length", "Ls / D", pts(&|r| r.length), Box::new(|t| SklarDietrich::at(t).length))),
        (
            "velocity",
            hop(
                "Mean particle velocity over a hop",
                "Up / sqrt(R g D)",
                pts(&|r| r.velocity),
                Box::new(|t| SklarDietrich::at(t).velocity),
            ),
        ),
        ("transport", q),
    ];
    let top_view: Vec<_> = runs
        .iter()
        .filter_map(|r| Some((series_of(&r.scene.case), r.shields?, r.moving_velocity?)))
        .map(|(series, theta, m)| (series, theta, m.mean, m.std_error))
        .collect();
    if let Some(first) = runs.iter().find(|r| r.moving_velocity.is_some()) {
        // u_s / sqrt(R g D) = 4.4 (sqrt(theta) - sqrt(theta_c)), theta_c of the first run's grains.
        let theta_c = first.theta_c_soulsby_whitehouse;
        let relation = move |theta: f64| lajeunesse_velocity(theta.max(0.0).sqrt(), theta_c.sqrt());
        panels.push((
            "moving",
            Panel {
                title: "Moving grains seen from above",
                x_label: "Shields number theta",
                y_label: "u_s / sqrt(R g D)",
                points: top_view,
                curves: vec![("Lajeunesse et al. (2010)", Box::new(relation), false)],
                x_range: (0.0, (theta_max * 20.0).ceil() / 20.0),
            },
        ));
    }
    // One drawing per plot, written both ways.
    panels
        .into_iter()
        .map(|(stem, p)| {
            let drawing = shapes(&p);
            (stem, super::plot::svg(WIDTH, HEIGHT, &drawing), png(&drawing))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_name_drops_only_the_stage_token() {
        assert_eq!(series_of("saltation_loglaw_hex_t2_nolift"), "saltation_loglaw_hex_nolift");
        assert_eq!(series_of("saltation_les_mobile_t0.5"), "saltation_les_mobile");
        assert_eq!(series_of("tall_test"), "tall_test");
    }

    #[test]
    fn plot_is_well_formed_xml_with_its_labels_escaped() {
        let p = Panel {
            title: "A & B",
            x_label: "x",
            y_label: "y",
            points: vec![("s<1>".into(), 1.0, 2.0, 0.1)],
            curves: vec![("fit & band", Box::new(|x| x), true)],
            x_range: (0.0, 4.0),
        };
        let svg = svg(&p);
        assert!(svg.contains("A &amp; B") && svg.contains("fit &amp; band") && svg.contains("s&lt;1&gt;"));
        assert!(!svg.contains(" & ") && svg.ends_with("</svg>\n"));
    }

    #[test]
    fn plot_axis_tops_are_round_numbers_at_or_above_the_data() {
        assert_eq!(nice_ceiling(3.2), 5.0);
        assert_eq!(nice_ceiling(10.0), 10.0);
        assert_eq!(nice_ceiling(0.011), 0.02);
    }
}
