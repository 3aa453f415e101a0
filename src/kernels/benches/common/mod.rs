//! What the distributed benches share: their arguments and their timing.

use std::time::Instant;

/// `--cells N` and `--repeat N` from the command line, each with its default.
pub fn cells_and_repeat(default_cells: usize, default_repeat: usize) -> (usize, usize) {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let (mut cells, mut repeat) = (default_cells, default_repeat);
    for pair in args.chunks(2) {
        match (pair[0].as_str(), pair.get(1).and_then(|v| v.parse().ok())) {
            ("--cells", Some(v)) => cells = v,
            ("--repeat", Some(v)) => repeat = v,
            _ => panic!("usage: [--cells N] [--repeat N]"),
        }
    }
    (cells, repeat)
}

/// The fastest of `repeat` runs of `run` [s], after two unmeasured ones.
pub fn fastest(repeat: usize, mut run: impl FnMut()) -> f64 {
    (0..repeat + 2)
        .map(|_| {
            let t = Instant::now();
            run();
            t.elapsed().as_secs_f64()
        })
        .skip(2)
        .fold(f64::INFINITY, f64::min)
}
