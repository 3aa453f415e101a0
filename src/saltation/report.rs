//! `saltus report`: saltation summaries against the flume record, as a Markdown table and SVG
//! plots. Hop heights, lengths and velocities are set against the Sklar & Dietrich (2004) fits
//! and their factor-2 band at the stage their threshold (theta_c = 0.03) gives; the transport
//! rate against Meyer-Peter & Müller, Wong & Parker and Pähtz & Durán at the run's Shields number.

use super::flume::{SklarDietrich, lajeunesse_velocity, meyer_peter_muller, pahtz_duran, wong_parker};
use super::summary::{Stat, Summary};
use crate::plot::{Axis, Chart, Figure, Series};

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

/// A drift with its error and whether it stands out of its error (beyond twice it).
fn drift(d: &Option<Stat>) -> String {
    match d {
        Some(s) if s.mean.is_finite() && s.std_error.is_finite() => {
            let verdict = if s.mean.abs() > 2.0 * s.std_error { "drifting" } else { "settled" };
            format!("{:+.4} ± {:.1e} ({verdict})", s.mean, s.std_error)
        }
        _ => "–".into(),
    }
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
           Meyer-Peter & Müller (1948) and Wong & Parker (2006) at the run's theta, both fitted to gravel \
           flumes, and with Pähtz & Durán (2020, from grain-scale simulations, its threshold taken as \
           the Soulsby–Whitehouse one; P&D). The q* drift is the \
           change of a least-squares line through q*'s batch means from the first batch to the last: \
           beyond twice its error the rate had not settled after the grains' release.\n\n";
    md += "| case | theta | T*_SW | T*_SD | hops | Hs/D centroid | Hs/D bottom | S&D Hs/D | ratio | Ls/D | S&D Ls/D | ratio | Up | S&D Up | ratio | q* | MPM | W&P | P&D |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in runs {
        let theta = r.shields.unwrap_or(f64::NAN);
        let t_sd = r.transport_stage_comparison.unwrap_or(f64::NAN);
        let fit = SklarDietrich::at(t_sd);
        md += &format!(
            "| {} | {:.4} | {:.2} | {:.2} | {} | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.4} | {:.4} | {:.4} |\n",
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
            pahtz_duran(theta, r.theta_c_soulsby_whitehouse),
        );
    }
    md += "\n| case | moving / fixed grains | averaged over [s] | bounces | take-off angle [deg] | impact angle [deg] | hop duration [s] | q_s (flux) [m²/s] | q_s (face) [m²/s] | q* drift across window | run time [s] |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in runs {
        md += &format!(
            "| {} | {} / {} | {:.3} | {} | {} | {} | {} | {:.3e} | {:.3e} | {} | {:.0} |\n",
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
            drift(&r.einstein_drift),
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

/// Rows `(series, x, statistic)` grouped into one measured series per name (sorted by name),
/// each point a statistic's mean with its standard error; rows without a statistic or off the
/// axes are left out.
fn by_series(rows: impl IntoIterator<Item = (String, f64, Option<Stat>)>) -> Vec<Series> {
    let rows: Vec<(String, f64, Stat)> = rows
        .into_iter()
        .filter_map(|(n, x, s)| s.map(|s| (n, x, s)))
        .filter(|(_, x, s)| x.is_finite() && s.mean.is_finite())
        .collect();
    let mut names: Vec<&String> = rows.iter().map(|r| &r.0).collect();
    names.sort();
    names.dedup();
    names
        .into_iter()
        .map(|name| {
            let points = rows.iter().filter(|r| &r.0 == name).map(|(_, x, s)| (*x, s.mean, s.std_error));
            Series::measured(name.clone(), points)
        })
        .collect()
}

/// Every run as a row of `by_series`: its series, its abscissa and its statistic.
fn rows<'r>(
    runs: &'r [Summary],
    x: impl Fn(&Summary) -> f64 + 'r,
    y: impl Fn(&Summary) -> Option<Stat> + 'r,
) -> impl Iterator<Item = (String, f64, Option<Stat>)> + 'r {
    runs.iter().map(move |r| (series_of(&r.scene.case), x(r), y(r)))
}

/// The plots of a report, each with its file stem: hop height, length and velocity against the
/// stage beside Sklar & Dietrich, the transport rate beside Meyer-Peter & Müller and Wong &
/// Parker, and, where measured, the moving grains' velocity beside Lajeunesse et al.; every
/// point with its standard error.
pub fn plots(runs: &[Summary]) -> Vec<(&'static str, Figure)> {
    let stage = |r: &Summary| r.transport_stage_comparison.unwrap_or(f64::NAN);
    let x_max = runs.iter().map(stage).filter(|t| t.is_finite()).fold(4.0, f64::max).ceil();
    let theta_max = runs.iter().filter_map(|r| r.shields).fold(0.16, f64::max);
    let theta_axis = || Axis::linear("Shields number theta").range(0.0, (theta_max * 20.0).ceil() / 20.0);
    let hop = |title: &str, y_label: &str, y: &dyn Fn(&Summary) -> Stat, fit: fn(f64) -> f64| {
        let chart = Chart::new(
            title,
            Axis::linear("transport stage T* (theta_c = 0.03)").range(0.0, x_max),
            Axis::linear(y_label),
        )
        .curve("Sklar & Dietrich (2004)", fit, Some(2.0));
        by_series(rows(runs, stage, |r| Some(y(r)))).into_iter().fold(chart, Chart::with)
    };
    let mut charts = vec![
        (
            "height",
            hop("Saltation height (centroid above resting level)", "Hs / D", &|r| r.height_centroid, |t| {
                SklarDietrich::at(t).height
            }),
        ),
        ("length", hop("Saltation length", "Ls / D", &|r| r.length, |t| SklarDietrich::at(t).length)),
        (
            "velocity",
            hop("Mean particle velocity over a hop", "Up / sqrt(R g D)", &|r| r.velocity, |t| {
                SklarDietrich::at(t).velocity
            }),
        ),
    ];
    let mut q = Chart::new("Bedload transport rate", theta_axis(), Axis::linear("q* = q_s / sqrt(R g D^3)"))
        .curve("Meyer-Peter & Müller (1948)", meyer_peter_muller, Some(2.0))
        .curve("Wong & Parker (2006)", wong_parker, None);
    if let Some(first) = runs.first() {
        // The threshold of the first run's grains, as for the moving grains' relation below.
        let theta_t = first.theta_c_soulsby_whitehouse;
        q = q.curve("Pähtz & Durán (2020)", move |theta: f64| pahtz_duran(theta, theta_t), None);
    }
    let shields = |r: &Summary| r.shields.unwrap_or(f64::NAN);
    charts.push((
        "transport",
        by_series(rows(runs, shields, |r| Some(r.einstein_number))).into_iter().fold(q, Chart::with),
    ));
    if let Some(first) = runs.iter().find(|r| r.moving_velocity.is_some()) {
        // u_s / sqrt(R g D) = 4.4 (sqrt(theta) - sqrt(theta_c)), theta_c of the first run's grains.
        let theta_c = first.theta_c_soulsby_whitehouse;
        let moving = Chart::new("Moving grains seen from above", theta_axis(), Axis::linear("u_s / sqrt(R g D)"))
            .curve(
                "Lajeunesse et al. (2010)",
                move |theta: f64| lajeunesse_velocity(theta.max(0.0).sqrt(), theta_c.sqrt()),
                None,
            );
        charts.push((
            "moving",
            by_series(rows(runs, shields, |r| r.moving_velocity)).into_iter().fold(moving, Chart::with),
        ));
    }
    charts.into_iter().map(|(stem, c)| (stem, Figure::of(&c))).collect()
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
    fn every_run_is_a_point_of_its_series_with_its_error() {
        let stat = |mean| Some(Stat { mean, std_error: 0.01, count: 12 });
        let series = by_series([
            ("les_mobile".to_string(), 0.1, stat(0.05)),
            ("les_mobile".to_string(), 0.2, stat(0.07)),
            ("loglaw_mobile".to_string(), 0.1, stat(0.04)),
            ("loglaw_mobile".to_string(), 0.3, None),
            ("loglaw_mobile".to_string(), f64::NAN, stat(0.04)),
        ]);
        let names: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(names, ["les_mobile", "loglaw_mobile"]);
        assert_eq!(series[0].points.len(), 2);
        assert_eq!((series[0].points[1].x, series[0].points[1].y, series[0].points[1].error), (0.2, 0.07, 0.01));
        assert_eq!(series[1].points.len(), 1, "no statistic, or no abscissa: no point");
    }
}
