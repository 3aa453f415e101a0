//! The peers' figures beside saltus's: read from `target/peers/peers.csv`, which the peers' harness
//! (`../shared/peers/run.py` beside the project) writes, or measured now by running that harness
//! from the benchmark itself. A ratio means something only when both figures come from one
//! sitting on one machine, so the file's age is printed with every table.

use std::path::PathBuf;
use std::process::Command;
use std::time::SystemTime;

/// One line of `peers.csv`.
#[derive(Clone, Debug)]
pub struct PeerRow {
    pub code: String,
    pub workload: String,
    pub size: usize,
    /// Particle-steps or cell-steps per second on one core, the fastest of the harness's runs.
    pub per_second: f64,
}

/// The peer figures of one sitting.
pub struct Peers {
    pub rows: Vec<PeerRow>,
    /// Hours since the file was written.
    pub age_hours: f64,
}

/// Older than this, a peers file is not of this sitting.
pub const SITTING_HOURS: f64 = 3.0;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where the harness writes its figures and the DEM initial states.
pub fn peers_dir() -> PathBuf {
    root().join("target/peers")
}

/// Runs the peers' harness now with `args` (e.g. `--dem 10000 --steps 5000`); its own output
/// goes to the terminal.
pub fn run_harness(args: &[String]) -> Result<(), String> {
    let script = std::env::var_os("SALTUS_PEERS_HARNESS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared/peers/run.py"));
    if !script.exists() {
        return Err(format!("the peers' harness {} is not there (set SALTUS_PEERS_HARNESS)", script.display()));
    }
    println!("running the peers' harness: python3 {} {}", script.display(), args.join(" "));
    let status = Command::new("python3")
        .arg(&script)
        .args(args)
        .args(["--out", &peers_dir().display().to_string()])
        .current_dir(root())
        .status()
        .map_err(|e| format!("python3: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("the peers' harness failed ({status})")) }
}

/// The figures in `target/peers/peers.csv`, if the harness has written it.
pub fn load() -> Option<Peers> {
    let path = peers_dir().join("peers.csv");
    let text = std::fs::read_to_string(&path).ok()?;
    let age_hours = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| SystemTime::now().duration_since(t).ok())
        .map_or(f64::INFINITY, |d| d.as_secs_f64() / 3600.0);
    let rows = text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some(PeerRow {
                code: f.first()?.to_string(),
                workload: f.get(1)?.to_string(),
                size: f.get(2)?.parse().ok()?,
                per_second: f.get(5)?.parse().ok()?,
            })
        })
        .collect();
    Some(Peers { rows, age_hours })
}

impl PeerRow {
    fn is(&self, code: &str, workload: &str, size: usize) -> bool {
        self.code == code && self.workload == workload && self.size == size
    }
}

impl Peers {
    pub fn get(&self, code: &str, workload: &str, size: usize) -> Option<f64> {
        self.rows.iter().find(|r| r.is(code, workload, size)).map(|r| r.per_second)
    }

    /// Keeps, of each figure, the faster of these and `other`'s: the fastest over rounds.
    pub fn keep_fastest(&mut self, other: Peers) {
        for r in other.rows {
            match self.rows.iter_mut().find(|m| m.is(&r.code, &r.workload, r.size)) {
                Some(m) => m.per_second = m.per_second.max(r.per_second),
                None => self.rows.push(r),
            }
        }
        self.age_hours = self.age_hours.min(other.age_hours);
    }

    /// A line saying when the peers were measured, and whether that is this sitting.
    pub fn sitting(&self) -> String {
        let when = format!("peers measured {:.1} h ago (target/peers/peers.csv)", self.age_hours);
        if self.age_hours <= SITTING_HOURS {
            when
        } else {
            format!(
                "{when}: NOT this sitting, the ratios below compare two different machine states; rerun with --peers run"
            )
        }
    }
}

/// The CPU model of this machine, for the record beside the ratios.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}
