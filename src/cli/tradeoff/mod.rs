//! `saltus tradeoff CASE --knob KEY --values V1;V2;...`: what a knob's settings cost and what
//! they do to the scene's observables, against a reference run (or published data).
//!
//! The reference is `--reference`, else the first value listed (list the finest first); a
//! channel without `--reference` is compared with Moser, Kim & Mansour (1999). Statistical
//! observables (saltation) carry 95 % intervals from their batch means; a setting is within a
//! tolerance only when the whole interval of its error is.

mod front;
mod knob;
mod observe;

use front::Error;
use observe::{Measured, Scene};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `saltus tradeoff` was asked.
pub struct Request<'a> {
    pub case: &'a Path,
    pub knob: &'a str,
    pub values: &'a str,
    pub reference: Option<&'a str>,
    /// Folder for the CSV and the plots.
    pub out: Option<&'a Path>,
    /// Runs per setting; the cost is the fastest.
    pub repeat: u32,
}

/// One setting and what it gave (or why it was refused).
struct Row {
    label: String,
    outcome: Result<Measured, String>,
}

/// Tolerances of the summary table.
const TOLERANCES: [f64; 3] = [0.01, 0.05, 0.10];

pub fn command(req: &Request, bad_input: u8) -> ExitCode {
    let refuse = |m: String| {
        eprintln!("error: {m}");
        ExitCode::from(bad_input)
    };
    let (base, text) = match saltus::case::Case::load_with_text(req.case) {
        Ok(c) => c,
        Err(e) => return refuse(e.to_string()),
    };
    let origin = req.case.display().to_string();
    if !req.knob.contains('.') && !knob::DERIVED.iter().any(|d| d.0 == req.knob) {
        let derived: Vec<String> = knob::DERIVED.iter().map(|d| format!("{} ({})", d.0, d.1)).collect();
        return refuse(format!(
            "--knob {}: not a knob; allowed a case key path such as forces.basset.window_steps or contacts.youngs_modulus, or one of: {}",
            req.knob,
            derived.join("; ")
        ));
    }
    let values = knob::parse_values(req.values);
    if values.is_empty() {
        return refuse(format!(
            "--values {:?}: no settings; give them separated by ';', e.g. \"1e-4;2e-4\"",
            req.values
        ));
    }
    let scene = match Scene::of(&base) {
        Ok(s) => s,
        Err(e) => return refuse(e),
    };
    if req.repeat == 0 {
        return refuse("--repeat 0: allowed 1 or more".into());
    }
    let run = |v: &toml::Value| -> Result<Measured, String> {
        let case = knob::apply(&text, &origin, req.knob, v)?;
        let mut best: Option<Measured> = None;
        for _ in 0..req.repeat {
            let m = observe::measure(&case, scene)?;
            if best.as_ref().is_none_or(|b| m.cost < b.cost) {
                best = Some(m);
            }
        }
        Ok(best.expect("one run at least"))
    };
    // The reference.
    let reference_value = req.reference.map(knob::parse_value);
    let (reference_run, reference, reference_label) = match (&reference_value, scene) {
        (None, Scene::Channel) => {
            (None, observe::channel_reference(), "Moser, Kim & Mansour (1999), Re_tau = 178".to_string())
        }
        (r, _) => {
            let v = r.clone().unwrap_or_else(|| values[0].clone());
            eprintln!("tradeoff: reference {} = {}", req.knob, knob::label(&v));
            match run(&v) {
                Ok(m) => (Some((v.clone(), m.clone())), m.observed, format!("{} = {}", req.knob, knob::label(&v))),
                Err(e) => return refuse(format!("the reference {} = {}: {e}", req.knob, knob::label(&v))),
            }
        }
    };
    let mut rows = Vec::new();
    for (i, v) in values.iter().enumerate() {
        eprintln!("tradeoff: setting {}/{}: {} = {}", i + 1, values.len(), req.knob, knob::label(v));
        // Runs are deterministic: the reference's setting is not run a second time.
        let outcome = match &reference_run {
            Some((rv, m)) if rv == v => Ok(m.clone()),
            _ => run(v),
        };
        rows.push(Row { label: knob::label(v), outcome });
    }
    let names = scene.names();
    let report = table(req, &base.name, &reference_label, &reference, &rows, names);
    print!("{report}");
    let dir =
        req.out.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(format!("tradeoff_{}_{}", base.name, req.knob)));
    match write_files(&dir, req, &base.name, &reference, &rows, names) {
        Ok(paths) => {
            for p in paths {
                println!("wrote       {}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn errors(m: &Measured, reference: &[observe::Observed]) -> Vec<Error> {
    m.observed.iter().zip(reference).map(|(o, r)| Error::of(*o, *r)).collect()
}

fn table(
    req: &Request,
    case: &str,
    reference_label: &str,
    reference: &[observe::Observed],
    rows: &[Row],
    names: &[(&str, &str)],
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n{case}: {} against the reference {reference_label}", req.knob);
    let mut head = format!("| {} |", req.knob);
    let mut rule = String::from("|---|");
    for (n, u) in names {
        head += &format!(" {n} [{u}] | error |");
        rule += "---|---|";
    }
    let _ = writeln!(s, "{head} wall s per simulated s |");
    let _ = writeln!(s, "{rule}---|");
    let mut line = String::from("| reference |");
    for r in reference {
        line += &format!(" {} | |", value(r));
    }
    let _ = writeln!(s, "{line} |");
    for row in rows {
        match &row.outcome {
            Ok(m) => {
                let mut line = format!("| {} |", row.label);
                for (o, e) in m.observed.iter().zip(errors(m, reference)) {
                    line += &format!(" {} | {} |", value(o), percent(&e));
                }
                let _ = writeln!(s, "{line} {:.3e} |", m.cost);
            }
            Err(e) => {
                let _ = writeln!(s, "| {} | refused or failed: {e} |", row.label);
            }
        }
    }
    let _ = writeln!(s, "\nCheapest setting within 1 % / 5 % / 10 % of the reference (95 % confidence), and its cost:");
    for (k, (n, _)) in names.iter().enumerate() {
        let picks: Vec<String> = TOLERANCES
            .iter()
            .map(|&tol| {
                rows.iter()
                    .filter_map(|r| r.outcome.as_ref().ok().map(|m| (r, m)))
                    .filter(|(_, m)| errors(m, reference)[k].within(tol))
                    .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
                    .map_or("no setting".to_string(), |(r, m)| format!("{} ({:.2e} s/s)", r.label, m.cost))
            })
            .collect();
        let _ = writeln!(s, "  {n:<14} {}", picks.join(" / "));
    }
    s
}

fn value(o: &observe::Observed) -> String {
    if o.half_width.is_infinite() {
        format!("{:.4e} ± ? (one batch)", o.value)
    } else if o.half_width > 0.0 {
        format!("{:.4e} ± {:.1e}", o.value, o.half_width)
    } else {
        format!("{:.6e}", o.value)
    }
}

fn percent(e: &Error) -> String {
    if e.half_width.is_infinite() {
        format!("{:.3} % ± ?", 100.0 * e.relative)
    } else if e.half_width > 0.0 {
        format!("{:.3} ± {:.3} %", 100.0 * e.relative, 100.0 * e.half_width)
    } else {
        format!("{:.3e} %", 100.0 * e.relative)
    }
}

fn write_files(
    dir: &Path,
    req: &Request,
    case: &str,
    reference: &[observe::Observed],
    rows: &[Row],
    names: &[(&str, &str)],
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut csv = String::from(
        "knob,setting,observable,unit,value,half_width_95,relative_error,error_half_width_95,wall_seconds_per_simulated_second,status\n",
    );
    for (r, (n, u)) in reference.iter().zip(names) {
        let _ = writeln!(csv, "{},reference,{n},{u},{:e},{:e},0,0,,reference", req.knob, r.value, r.half_width);
    }
    let mut points = Vec::new();
    for row in rows {
        match &row.outcome {
            Ok(m) => {
                let errs = errors(m, reference);
                for ((o, e), (n, u)) in m.observed.iter().zip(&errs).zip(names) {
                    let _ = writeln!(
                        csv,
                        "{},\"{}\",{n},{u},{:e},{:e},{:e},{:e},{:e},ok",
                        req.knob, row.label, o.value, o.half_width, e.relative, e.half_width, m.cost
                    );
                }
                let worst = errs.iter().copied().max_by(|a, b| a.upper().total_cmp(&b.upper()));
                let worst = worst.unwrap_or(Error { relative: 0.0, half_width: 0.0 });
                let label = if worst.upper() == 0.0 { format!("{} (reference)", row.label) } else { row.label.clone() };
                points.push((label, m.cost, worst));
            }
            Err(e) => {
                let _ = writeln!(csv, "{},\"{}\",,,,,,,,\"{}\"", req.knob, row.label, e.replace('"', "'"));
            }
        }
    }
    // Not `with_extension`: case names may hold dots (`..._t0.5`).
    let path = |ext: &str| dir.join(format!("{case}_{}.{ext}", req.knob.replace('.', "_")));
    let figure = front::plot(&format!("{case}: {}", req.knob), &points);
    let png = figure.png()?;
    let files = [(path("csv"), csv.into_bytes()), (path("svg"), figure.svg().into_bytes()), (path("png"), png)];
    let mut written = Vec::new();
    for (path, bytes) in files {
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
