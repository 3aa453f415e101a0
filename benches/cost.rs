//! What the saltation scenes cost per simulated second, and where a step's time goes: the
//! table in docs/benchmarks/saltation-cost.md.
//!
//! `cargo bench --bench cost -- [--scenes loglaw_mobile,les_mobile,loglaw_hex,demo]
//!  [--repeat 3] [--threads 2] [--spin-up 3] [--before BIN --before-rev REV]`
//!
//! Each scene runs for its window (`WINDOW`, from its case's own start; the LES mobile bed from
//! a flow first developed over the frozen bed for `--spin-up` seconds), `--repeat` times one
//! after another; its cost is the fastest run's wall seconds per simulated second, split by
//! stage of the particle step. `--before BIN --before-rev REV` also runs another build of
//! saltus (`BIN`, e.g. one built from an earlier commit) on the cases as they were at git
//! revision `REV`, the same windows and repeats interleaved with this build's, so that both
//! figures come from the same sitting.

use saltus::case::Case;
use saltus::systems::run::Simulation;
use saltus::systems::stage_times::{STAGES, StageSplit};
use std::path::{Path, PathBuf};
use std::process::Command;
use toml::{Table, Value};

/// A scene of the cost table: its tag, case file, simulated window [s] and goal [s per s].
struct Scene {
    tag: &'static str,
    case: &'static str,
    window: f64,
    goal: f64,
}

const SCENES: [Scene; 4] = [
    Scene { tag: "loglaw_mobile", case: "cases/saltation_loglaw_mobile_t2.toml", window: 0.05, goal: 150.0 },
    Scene { tag: "les_mobile", case: "cases/saltation_les_mobile_t2.toml", window: 0.05, goal: 150.0 },
    Scene { tag: "loglaw_hex", case: "cases/saltation_loglaw_hex_t2.toml", window: 0.1, goal: 15.0 },
    Scene { tag: "demo", case: "cases/saltation_demo.toml", window: 0.5, goal: 10.0 },
];

struct Options {
    scenes: Vec<String>,
    repeat: usize,
    threads: usize,
    spin_up: f64,
    before: Option<(PathBuf, String)>,
}

fn options() -> Options {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut o = Options {
        scenes: SCENES.iter().map(|s| s.tag.to_string()).collect(),
        repeat: 3,
        threads: 2,
        spin_up: 3.0,
        before: None,
    };
    let (mut bin, mut rev) = (None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next().cloned().unwrap_or_else(|| panic!("{a} takes a value"));
        match a.as_str() {
            "--scenes" => o.scenes = v.split(',').map(str::to_string).collect(),
            "--repeat" => o.repeat = v.parse().expect("--repeat takes a count"),
            "--threads" => o.threads = v.parse().expect("--threads takes a count"),
            "--spin-up" => o.spin_up = v.parse().expect("--spin-up takes seconds"),
            "--before" => bin = Some(PathBuf::from(v)),
            "--before-rev" => rev = Some(v),
            other => panic!("unknown argument {other}"),
        }
    }
    o.before = match (bin, rev) {
        (Some(b), Some(r)) => Some((b, r)),
        (None, None) => None,
        _ => panic!("--before and --before-rev go together"),
    };
    for s in &o.scenes {
        assert!(SCENES.iter().any(|k| k.tag == s), "--scenes {s}: one of loglaw_mobile, les_mobile, loglaw_hex, demo");
    }
    o
}

fn main() {
    let o = options();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).expect("repository root");
    let out = root.join("target/cost");
    std::fs::create_dir_all(&out).expect("target/cost");
    println!("| scene | grains moving / fixed | before [s per s] | now [s per s] | ratio | goal |");
    println!("|---|---|---|---|---|---|");
    let mut splits = Vec::new();
    for scene in SCENES.iter().filter(|s| o.scenes.iter().any(|t| t == s.tag)) {
        let text = std::fs::read_to_string(scene.case).expect("case file");
        let flow = scene.case.contains("_les_").then(|| spin_up(&text, scene, &o, &out));
        let now_text = windowed(&text, scene, &o, flow.as_deref());
        let before_text = o.before.as_ref().map(|(_, rev)| {
            let old = git_show(rev, scene.case);
            windowed(&old, scene, &o, flow.as_deref())
        });
        let case = Case::from_toml_str(&now_text, scene.case).unwrap_or_else(|e| panic!("{}: {e}", scene.case));
        let (mut now, mut before) = (f64::INFINITY, f64::INFINITY);
        let mut split = StageSplit::default();
        for _ in 0..o.repeat {
            if let (Some((bin, _)), Some(t)) = (&o.before, &before_text) {
                before = before.min(run_other(bin, t, scene, &out));
            }
            let (cost, s) = run_here(&case);
            if cost < now {
                (now, split) = (cost, s);
            }
        }
        let grains = case.grains();
        let fixed = grains.iter().filter(|g| g.fixed).count();
        let before_cell = if before.is_finite() { format!("{before:.1}") } else { "–".into() };
        let ratio = if before.is_finite() { format!("{:.2}x", before / now) } else { "–".into() };
        println!(
            "| {} | {} / {fixed} | {before_cell} | {now:.1} | {ratio} | <= {} |",
            scene.tag,
            grains.len() - fixed,
            scene.goal
        );
        splits.push((scene.tag, split));
    }
    println!("\nShare of the step by stage (the fastest run of each scene, this build):\n");
    println!("| scene | {} |", STAGES.join(" | "));
    println!("|---|{}", "---|".repeat(STAGES.len()));
    for (tag, s) in splits {
        let total = s.total().max(f64::MIN_POSITIVE);
        let cells: Vec<String> = s.seconds.iter().map(|t| format!("{:.0} %", 100.0 * t / total)).collect();
        println!("| {tag} | {} |", cells.join(" | "));
    }
}

/// The case text of `scene` set to run its window: from its start, statistics from the start,
/// the bed file found from the repository root, `threads` threads, and for a resolved flow the
/// developed `flow` as its initial field.
fn windowed(text: &str, scene: &Scene, o: &Options, flow: Option<&str>) -> String {
    let mut t: Table = toml::from_str(text).expect("case TOML");
    set(&mut t, &["time", "end"], Value::Float(scene.window));
    if t.contains_key("statistics") {
        set(&mut t, &["statistics", "start"], Value::Float(0.0));
    }
    if let Some(path) = t.get("particles").and_then(|p| p.get("bed_file")).and_then(|b| b.get("path")) {
        let beside = Path::new(scene.case).parent().expect("cases/").join(path.as_str().expect("a path"));
        let absolute = std::fs::canonicalize(&beside).expect("the bed file");
        set(&mut t, &["particles", "bed_file", "path"], Value::String(absolute.display().to_string()));
    }
    if t.get("contacts").is_some() {
        set(&mut t, &["contacts", "threads"], Value::Integer(o.threads as i64));
    }
    if let Some(flow) = flow {
        set(&mut t, &["fluid", "les", "load"], Value::String(flow.into()));
        set(&mut t, &["fluid", "les", "threads"], Value::Integer(o.threads as i64));
    }
    toml::to_string(&t).expect("case TOML")
}

fn set(t: &mut Table, path: &[&str], v: Value) {
    let (last, tables) = path.split_last().expect("a key");
    let mut here = t;
    for k in tables {
        here = here.entry(*k).or_insert(Value::Table(Table::new())).as_table_mut().expect("a table");
    }
    here.insert(last.to_string(), v);
}

/// Develops the flow of a resolved-flow scene over its frozen bed for `o.spin_up` seconds (once:
/// kept in `out` for later sittings) and returns the saved field's path.
fn spin_up(text: &str, scene: &Scene, o: &Options, out: &Path) -> String {
    let path = out.join(format!("{}_{}s.flow.les", scene.tag, o.spin_up));
    if path.exists() {
        return path.display().to_string();
    }
    let mut case = Case::from_toml_str(text, scene.case).expect("case");
    case.name = format!("{}_flow", case.name);
    case.particles.lattice = None;
    case.particles.loaded_bed.iter_mut().for_each(|g| g.fixed = true);
    case.statistics = None;
    case.time.end = o.spin_up;
    case.time.dem_substeps = 1;
    case.time.coupling_substeps = 1;
    case.time.step *= 4.0;
    let les = case.fluid.les.as_mut().expect("a resolved flow");
    les.save = Some(path.display().to_string());
    les.threads = o.threads;
    let began = std::time::Instant::now();
    let mut sim = Simulation::new(&case, None).expect("the flow case builds");
    sim.run(|_| {}).unwrap_or_else(|e| panic!("{}: {e}", case.name));
    eprintln!("{}: flow developed over {} s in {:.0} s", scene.tag, o.spin_up, began.elapsed().as_secs_f64());
    path.display().to_string()
}

/// This build's cost of `case` [wall s per simulated s] and its split by stage.
fn run_here(case: &Case) -> (f64, StageSplit) {
    let mut sim = Simulation::new(case, None).expect("the case builds");
    sim.time_stages();
    let began = std::time::Instant::now();
    sim.run(|_| {}).unwrap_or_else(|e| panic!("{}: {e}", case.name));
    let wall = began.elapsed().as_secs_f64();
    (wall / case.time.end, sim.world().resource::<StageSplit>().clone())
}

/// Another build's cost of the case `text` [wall s per simulated s], from the wall time it reports.
fn run_other(bin: &Path, text: &str, scene: &Scene, out: &Path) -> f64 {
    let file = out.join(format!("before_{}.toml", scene.tag));
    std::fs::write(&file, text).expect("case written");
    let run = Command::new(bin)
        .args(["run", &file.display().to_string(), "--out", &out.join("before.mcap").display().to_string()])
        .output()
        .expect("the other build runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{} failed: {}{}", bin.display(), stdout, String::from_utf8_lossy(&run.stderr));
    let wall: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("wall time"))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|w| w.parse().ok())
        .expect("the other build prints its wall time");
    wall / scene.window
}

/// A file as it was at git revision `rev`.
fn git_show(rev: &str, path: &str) -> String {
    let out = Command::new("git").args(["show", &format!("{rev}:{path}")]).output().expect("git runs");
    assert!(out.status.success(), "git show {rev}:{path}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8")
}
