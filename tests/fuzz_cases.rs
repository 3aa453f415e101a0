//! Property-based fuzzing of the case parser and validator: thousands of cases made by mutating
//! the repository's own (numbers replaced by extremes and non-numbers, lines deleted, repeated
//! or swapped, keys misspelt, text cut short) must each be accepted or refused with a message
//! naming a key, never panic; an accepted one must build and take its first steps without a
//! panic (a fault is an answer too).

mod common;
use common::repo_path;
use proptest::prelude::*;
use saltus::case::{Case, CaseError, FluidKind};
use saltus::systems::run::{RunError, Simulation};
use std::path::PathBuf;

fn cases() -> &'static [(PathBuf, String)] {
    static CASES: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
    CASES.get_or_init(|| {
        let mut v: Vec<_> = std::fs::read_dir(repo_path("cases"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                p.extension().is_some_and(|e| e == "toml") && !p.file_name().unwrap().to_string_lossy().starts_with('.')
            })
            .map(|p| {
                // The case as run: a case that extends another, merged with its base.
                let (_, text) = Case::load_with_text(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                (p, text)
            })
            .collect();
        v.sort();
        v
    })
}

/// Values a number in a case is replaced by: the edges of f64, non-numbers, wrong types.
const VALUES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "2",
    "1e-300",
    "-1e-300",
    "1e300",
    "-1e300",
    "1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "4294967296",
    "0.5",
    "3",
    "\"text\"",
    "true",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0, 4.0]",
    "{}",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// The `k`th number in the text becomes `VALUES[v]`, or the original times `10^scale`.
    Number {
        k: usize,
        v: usize,
        scale: i32,
    },
    DeleteLine(usize),
    RepeatLine(usize),
    SwapLines(usize, usize),
    /// A key loses its `c`th character.
    Misspell {
        line: usize,
        c: usize,
    },
    /// The text ends after this fraction of its bytes (per mille).
    Cut(u16),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        12 => (any::<usize>(), 0..VALUES.len() + 6, -8i32..9).prop_map(|(k, v, scale)| Mutation::Number { k, v, scale }),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::RepeatLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(line, c)| Mutation::Misspell { line, c }),
        1 => (0u16..1000).prop_map(Mutation::Cut),
    ]
}

/// Byte ranges of the numbers in `text` (outside comments).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        let b = code.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let starts = (b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'));
            if starts && code[..i].matches('"').count() % 2 == 0 {
                let mut j = i + 1;
                while j < b.len() && (b[j].is_ascii_alphanumeric() || matches!(b[j], b'.' | b'-' | b'+' | b'_')) {
                    j += 1;
                }
                out.push((offset + i, offset + j));
                i = j;
            } else {
                i += 1;
            }
        }
        offset += line.len();
    }
    out
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let n = lines.len().max(1);
    let join = |v: Vec<&str>| v.join("\n") + "\n";
    match *m {
        Mutation::Number { k, v, scale } => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (a, b) = nums[k % nums.len()];
            let new = match VALUES.get(v) {
                Some(s) => s.to_string(),
                None => match text[a..b].parse::<f64>() {
                    Ok(x) => format!("{:e}", x * 10f64.powi(scale)),
                    Err(_) => "-1".to_string(),
                },
            };
            format!("{}{}{}", &text[..a], new, &text[b..])
        }
        Mutation::DeleteLine(i) => {
            let mut v = lines.clone();
            if !v.is_empty() {
                v.remove(i % n);
            }
            join(v)
        }
        Mutation::RepeatLine(i) => {
            let mut v = lines.clone();
            if !v.is_empty() {
                let l = v[i % n];
                v.insert(i % n, l);
            }
            join(v)
        }
        Mutation::SwapLines(a, b) => {
            let mut v = lines.clone();
            if !v.is_empty() {
                v.swap(a % n, b % n);
            }
            join(v)
        }
        Mutation::Misspell { line, c } => {
            let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
            if let Some((l, eq)) = v.get_mut(line % n).and_then(|l| l.find('=').map(|eq| (l, eq))) {
                let key = l[..eq].trim_end().to_string();
                if !key.is_empty() && key.is_ascii() {
                    let cut = c % key.len();
                    *l = format!("{}{}{}", &key[..cut], &key[cut + 1..], &l[key.len()..]);
                }
            }
            v.join("\n") + "\n"
        }
        Mutation::Cut(per_mille) => {
            let mut at = text.len() * per_mille as usize / 1000;
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text[..at].to_string()
        }
    }
}

/// Grains and LES cells the case would build, from its keys (to keep the fuzzing's runs small).
fn size(case: &Case) -> f64 {
    let p = &case.particles;
    let grains = p.grains.len() as f64
        + p.loaded_bed.len() as f64
        + p.generator.as_ref().map_or(0.0, |g| g.count as f64)
        + p.lattice.as_ref().map_or(0.0, |l| l.counts.iter().map(|&n| n as f64).product())
        + p.hex_bed
            .as_ref()
            .map_or(0.0, |h| h.layers as f64 * (h.extent[0] * h.extent[1] / (h.diameter * h.diameter)).max(1.0));
    let cells = case.fluid.les.as_ref().map_or(0.0, |l| l.cells.iter().map(|&n| n as f64).product());
    grains + cells / 10.0
}

/// What the fuzzed cases came to.
#[derive(Default)]
struct Tally {
    refused: std::sync::atomic::AtomicUsize,
    unparsed: std::sync::atomic::AtomicUsize,
    accepted: std::sync::atomic::AtomicUsize,
    built: std::sync::atomic::AtomicUsize,
}

fn count(a: &std::sync::atomic::AtomicUsize) {
    a.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

fn check(case_index: usize, mutations: &[Mutation], tally: &Tally) -> Result<(), TestCaseError> {
    let (path, original) = &cases()[case_index % cases().len()];
    let text = mutations.iter().fold(original.clone(), |t, m| apply(&t, m));
    match Case::from_toml_str(&text, path.to_str().unwrap()) {
        Err(CaseError::Invalid(problems)) => {
            count(&tally.refused);
            prop_assert!(!problems.is_empty());
            for p in &problems {
                prop_assert!(!p.key.is_empty() && !p.allowed.is_empty(), "a refusal names key and range: {p:?}");
            }
        }
        Err(e) => {
            count(&tally.unparsed);
            prop_assert!(!e.to_string().is_empty());
        }
        Ok(case) => {
            count(&tally.accepted);
            // An accepted case builds; small ones without a resolved flow take two steps (a
            // resolved flow's step may legitimately take many substeps).
            if size(&case) <= 5000.0 {
                match Simulation::new(&case, None) {
                    Ok(mut sim) => {
                        count(&tally.built);
                        if case.fluid.kind != FluidKind::Les {
                            for _ in 0..2.min(sim.total_steps()) {
                                if sim.step_once().is_some() {
                                    break;
                                }
                            }
                        }
                    }
                    Err(RunError::Input(e)) => prop_assert!(!e.is_empty()),
                    Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
                }
            }
        }
    }
    Ok(())
}

/// 3000 cases from a fixed seed, so that every CI run tries the same ones; `FUZZ_CASES` and
/// `FUZZ_SEED` widen the search (`FUZZ_SEED=random` for a fresh seed each run).
fn config() -> ProptestConfig {
    let env = |k: &str| std::env::var(k).ok();
    let rng_seed = match env("FUZZ_SEED").as_deref() {
        Some("random") => proptest::test_runner::RngSeed::Random,
        s => proptest::test_runner::RngSeed::Fixed(s.and_then(|s| s.parse().ok()).unwrap_or(20261217)),
    };
    ProptestConfig {
        cases: env("FUZZ_CASES").and_then(|s| s.parse().ok()).unwrap_or(3000),
        failure_persistence: None,
        rng_seed,
        ..ProptestConfig::default()
    }
}

#[test]
fn mutated_cases_are_accepted_or_refused_naming_a_key_never_a_panic() {
    let tally = Tally::default();
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let strategy = (any::<usize>(), prop::collection::vec(mutation(), 1..3));
    if let Err(e) = runner.run(&strategy, |(i, m)| check(i, &m, &tally)) {
        panic!("{e}");
    }
    let n = |a: &std::sync::atomic::AtomicUsize| a.load(std::sync::atomic::Ordering::Relaxed);
    println!(
        "{} cases: {} refused on their keys, {} not parsed, {} accepted ({} built and stepped)",
        runner.config().cases,
        n(&tally.refused),
        n(&tally.unparsed),
        n(&tally.accepted),
        n(&tally.built)
    );
    assert!(n(&tally.accepted) > 0 && n(&tally.refused) > 0, "the mutations reach both answers");
}

#[test]
fn the_mutations_reach_every_case_and_its_numbers() {
    // The fuzzing's reach, checked: every case file is read and has numbers to replace.
    assert!(cases().len() >= 10, "{} cases", cases().len());
    for (p, t) in cases() {
        let nums = numbers(t);
        assert!(nums.len() >= 5, "{}: {} numbers", p.display(), nums.len());
        for (a, b) in nums {
            assert!(
                t[a..b].parse::<f64>().is_ok() || t[a..b].parse::<i64>().is_ok(),
                "{}: '{}'",
                p.display(),
                &t[a..b]
            );
        }
    }
}

/// A valid snapshot of a short run of `cases/saltation_les.toml` with Basset's history and hop
/// statistics (every section a snapshot has), and the case it belongs to.
fn snapshot() -> &'static (Case, Vec<u8>) {
    static SNAPSHOT: std::sync::OnceLock<(Case, Vec<u8>)> = std::sync::OnceLock::new();
    SNAPSHOT.get_or_init(|| {
        let text = std::fs::read_to_string(repo_path("cases/saltation_les.toml"))
            .unwrap()
            .replace(
                "[forces.rotational_drag]",
                "[forces.rotational_drag]\n[forces.basset]\nmethod = \"window_tail\"\nwindow_steps = 8",
            )
            .replace(
                "[time]",
                "[statistics]\nstart = 0.0\nrest_level = 6.5e-4\nbed_top = 5.0e-4\nlift_off = 0.25\n\n[time]",
            )
            .replace("end = 0.02 ", "end = 1.0e-3 ");
        let case = Case::from_toml_str(&text, "snapshot fuzzing").unwrap();
        let mut sim = Simulation::new(&case, None).unwrap();
        sim.run(|_| {}).unwrap();
        let path = std::env::temp_dir().join(format!("saltus_fuzz_{}.snapshot", std::process::id()));
        sim.save_snapshot(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        (case, bytes)
    })
}

/// A snapshot altered past its checksum: `edits` (offset, byte, region) written into the body
/// (region 0: anywhere, mostly the flow's numbers; 1: the first 200 kB, the clock, grains and
/// contact list; 2: the last 4 kB, the statistics and frame counts), which is then cut to
/// `keep` per mille, and the header's length and checksum made to match, so that the body's
/// own reader meets the damage.
fn altered(bytes: &[u8], edits: &[(usize, u8, u8)], keep: u16) -> Vec<u8> {
    const HEADER: usize = 40;
    let mut body = bytes[HEADER..].to_vec();
    for &(at, b, region) in edits {
        let n = body.len();
        let at = match region % 3 {
            0 => at % n,
            1 => at % n.min(200_000),
            _ => n - 1 - at % n.min(4096),
        };
        body[at] = b;
    }
    body.truncate(body.len() * keep as usize / 1000);
    let mut out = bytes[..24].to_vec();
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&saltus::persist::fnv1a(&body).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

#[test]
fn altered_snapshots_are_refused_or_resumed_never_a_panic() {
    let (case, good) = snapshot();
    let digests = saltus::systems::checkpoint::accepted_digests(case);
    let (refused, resumed) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let cases = (config().cases / 10).max(1);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig { cases, ..config() });
    let strategy = (
        prop::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 0..6),
        prop_oneof![3 => Just(1000u16), 1 => 0u16..1000],
    );
    let result = runner.run(&strategy, |(edits, keep)| {
        let bytes = altered(good, &edits, keep);
        let mut sim = Simulation::new(case, None).unwrap();
        match saltus::systems::checkpoint::restore(sim.world_mut(), &bytes, digests) {
            Err(e) => {
                prop_assert!(!e.is_empty());
                prop_assert!(!(edits.is_empty() && keep == 1000), "the unaltered snapshot is refused: {e}");
                refused.set(refused.get() + 1);
            }
            Ok(_) => {
                // Whatever it now holds, the run steps or stops on its watchdog.
                for _ in 0..3 {
                    if sim.step_once().is_some() {
                        break;
                    }
                }
                resumed.set(resumed.get() + 1);
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (refused, resumed) = (refused.get(), resumed.get());
    println!("{} byte snapshot altered {cases} times: {refused} refused, {resumed} resumed and stepped", good.len());
    assert!(refused > 0 && resumed > 0, "both outcomes reached");
}
