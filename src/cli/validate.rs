//! `saltus validate`: a channel-flow case against Moser, Kim & Mansour (1999), run now or read
//! from a profile written earlier.

use super::run::{Continuity, run_then};
use super::{EXIT_BAD_INPUT, load, refuse};
use saltus::plot::{Axis, Chart, Corner, Figure, Series};
use std::path::Path;
use std::process::ExitCode;

/// Prints the MKM comparison table for a wall-unit profile and its skin friction.
fn print_comparison(profile: &[(f64, f64)], cf: f64) {
    println!(
        "skin friction C_f = {cf:.4e} vs MKM {:.3e}: {:+.2} %",
        saltus::validation::MKM_SKIN_FRICTION,
        100.0 * (cf / saltus::validation::MKM_SKIN_FRICTION - 1.0)
    );
    println!("{:>8} {:>9} {:>9} {:>9}", "y+", "MKM U+", "U+", "error");
    for r in saltus::validation::compare(profile) {
        match (r.ours, r.relative_error()) {
            (Some(u), Some(e)) => println!("{:>8.0} {:>9.3} {:>9.3} {:>+8.2}%", r.y_plus, r.reference, u, 100.0 * e),
            _ => println!("{:>8.0} {:>9.3} {:>9} {:>9}", r.y_plus, r.reference, "-", "-"),
        }
    }
}

pub(super) fn compare_csv(case_path: &Path, csv: &Path) -> ExitCode {
    let case = match load(Some(case_path)) {
        Ok((case, _)) => case,
        Err(e) => return refuse(&e),
    };
    let Some(spec) = case.fluid.les.as_ref() else {
        eprintln!("error: fluid.les: missing: `saltus validate` takes a channel-flow case ([fluid.les])");
        return ExitCode::from(EXIT_BAD_INPUT);
    };
    let text = match std::fs::read_to_string(csv) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: --from-csv {}: {e}", csv.display());
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    match saltus::validation::read_profile_csv(&text, spec.top == saltus::case::TopKind::NoSlip) {
        Ok((profile, cf)) => {
            println!("{}: profile from {}", case.name, csv.display());
            print_comparison(&profile, cf);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: --from-csv {}: not a saltus profile CSV ({e})", csv.display());
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

pub(super) fn validate(case_path: &Path, out: Option<&Path>) -> ExitCode {
    match load(Some(case_path)) {
        Ok((case, _)) if case.fluid.les.is_none() => {
            eprintln!("error: fluid.les: missing: `saltus validate` takes a channel-flow case ([fluid.les])");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        Err(e) => return refuse(&e),
        Ok(_) => {}
    }
    run_then(Some(case_path), out, None, Continuity::default(), |case, sim, wall| {
        let les = sim.world().resource::<saltus::systems::les_flow::LesFlow>();
        let spec = case.fluid.les.as_ref().expect("checked above");
        let closed = spec.top == saltus::case::TopKind::NoSlip;
        let Some(means) = les.statistics.means(&les.flow) else {
            eprintln!("error: no statistics: time.end is before fluid.les.statistics_from");
            return ExitCode::FAILURE;
        };
        let nu = les.flow.nu;
        let ut = means.friction_velocity();
        let profile = means.wall_units(nu, closed);
        let re_tau = ut * spec.shear_height() / nu;
        let kind = if closed { "closed" } else { "open" };
        println!();
        println!(
            "{kind} channel, {:?} cells, {:?} closure: Re_tau = {re_tau:.1} (u_tau {ut:.5e} m/s), {} samples over t = {:.3} .. {:.3} s ({:.1} h/u_tau)",
            spec.cells,
            spec.closure,
            les.statistics.samples,
            les.statistics.span.0,
            les.statistics.span.1,
            (les.statistics.span.1 - les.statistics.span.0) * ut / spec.shear_height()
        );
        let cf = means.skin_friction();
        println!("U_b = {:.5e} m/s, U_b+ = {:.3}", means.bulk, means.bulk / ut);
        print_comparison(&profile, cf);
        let stem = les.profiles.clone().unwrap_or_else(|| format!("{}_profiles.csv", case.name));
        let svg = std::path::Path::new(&stem).with_extension("svg");
        let title = format!("{} ({kind} channel, Re_tau {re_tau:.0}, C_f {cf:.3e})", case.name);
        let figure = profile_figure(&title, &profile);
        let png = match figure.png() {
            Ok(png) => png,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        for (path, bytes) in [(svg.clone(), figure.svg().into_bytes()), (svg.with_extension("png"), png)] {
            if let Err(e) = std::fs::write(&path, bytes) {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        }
        if les.profiles.is_none() {
            if let Err(e) = std::fs::write(&stem, means.csv(nu, les.statistics.span, les.statistics.samples)) {
                eprintln!("error: cannot write {stem}: {e}");
                return ExitCode::FAILURE;
            }
        }
        println!("profile CSV {stem}, plot {} (and .png)", svg.display());
        println!("run time    {wall:.1} s wall");
        ExitCode::SUCCESS
    })
}

/// U+ against y+ (log): the run's profile as a line, Moser, Kim & Mansour's as open circles.
fn profile_figure(title: &str, profile: &[(f64, f64)]) -> Figure {
    let chart = Chart::new(
        title,
        Axis::log("y+ = y u_tau / nu").range(0.5, 300.0),
        Axis::linear("U+ = U / u_tau").range(0.0, 22.0),
    )
    .with(Series::line("saltus", profile.iter().copied().filter(|p| p.0 <= 300.0)))
    .with(Series::reference("Moser, Kim & Mansour (1999), Re_tau 178", saltus::validation::MKM_U_PLUS))
    .legend(Corner::BottomRight);
    Figure::of(&chart)
}
