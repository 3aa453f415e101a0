//! The memory side of the LES step's roofline: how many bytes a step must stream per cell,
//! counted from its passes, and how fast this machine streams (a STREAM-style triad).

use std::time::Instant;

/// Arrays of one f64 per cell that one LES step streams, pass by pass, each array counted once
/// per pass that reads or writes it (neighbours assumed to come from cache: a lower bound).
/// Complex arrays of the Poisson solver count as two; its transforms act on half as many
/// complex values as there are cells (two real levels travel as one complex plane), each pair
/// of levels packed, transformed, transposed and unpacked in cache, so only the spectra cross
/// memory: written once, read and written by each Thomas sweep, read once.
pub const PASSES: &[(&str, f64)] = &[
    ("closure: read u, v, w; write nu_e (once a step)", 4.0),
    ("advection x3: read u, v, w; write adv", 3.0 * 6.0),
    ("stress x3: read u, v, w, nu_e; write xz, yz; read u, v, w, nu_e, xz, yz; write rhs", 3.0 * 15.0),
    ("update x3: per component read u, rhs, rhs_prev, adv (and a coupled flow's source); write u, rhs", 3.0 * 18.0),
    ("divergence x3: read u, v, w; write div", 3.0 * 4.0),
    (
        "Poisson x3: read f; write spectra (transforms in cache); Thomas sweep down and up; read spectra; write p; mean",
        3.0 * 17.0,
    ),
    ("correction x3: read p; read and write u, v, w", 3.0 * 7.0),
];

/// Bytes one LES step streams per cell, from [`PASSES`].
pub fn bytes_per_cell_step() -> f64 {
    8.0 * PASSES.iter().map(|p| p.1).sum::<f64>()
}

/// Triad `a = b + s c` bandwidth [bytes/s] over arrays of `n` f64 on `threads` threads, the
/// fastest of `repeat` sweeps, counting 24 bytes an element (two reads, one write).
pub fn triad(n: usize, threads: usize, repeat: usize) -> f64 {
    let mut a = vec![0.0f64; n];
    let b: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let c: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
    let sweeps = (1 << 27) / n.max(1) + 1;
    let mut best = f64::INFINITY;
    let chunk = n.div_ceil(threads.max(1));
    for _ in 0..repeat {
        let begun = Instant::now();
        // Each thread sweeps its own share the whole time: no thread start per sweep.
        std::thread::scope(|scope| {
            for ((a, b), c) in a.chunks_mut(chunk).zip(b.chunks(chunk)).zip(c.chunks(chunk)) {
                scope.spawn(move || {
                    for s in 0..sweeps {
                        let scale = 1.0 + s as f64 * 1e-9;
                        for ((x, y), z) in a.iter_mut().zip(b).zip(c) {
                            *x = y + scale * z;
                        }
                        std::hint::black_box(&mut *a);
                    }
                });
            }
        });
        best = best.min(begun.elapsed().as_secs_f64() / sweeps as f64);
    }
    24.0 * n as f64 / best
}
