//! Work split across threads by z levels, run on rayon's worker pool (started once, so a split
//! costs microseconds, not a thread start). Every cell is computed by the same arithmetic
//! whatever the split, so results are bit-identical for any thread count.

/// Below this many values per thread, spawning costs more than it saves.
const MIN_PER_THREAD: usize = 8192;

/// Ranges of levels `0..nz` for `threads` workers, as boundaries.
fn bounds(nz: usize, threads: usize) -> Vec<usize> {
    let n = threads.clamp(1, nz.max(1));
    (0..=n).map(|t| t * nz / n).collect()
}

/// Runs `f(k0, k1, chunks)` for contiguous level ranges, each in its own thread, where `chunks`
/// are the parts of `outs` holding levels `k0..k1` (each array laid out plane by plane, `plane`
/// values per level, at least `nz` levels).
pub fn by_levels<const N: usize, F>(nz: usize, plane: usize, threads: usize, outs: [&mut [f64]; N], f: F)
where
    F: Fn(usize, usize, [&mut [f64]; N]) + Sync,
{
    let threads = threads.min(plane * nz / MIN_PER_THREAD);
    if threads <= 1 || nz < 2 {
        f(0, nz, outs.map(|a| &mut a[..plane * nz]));
        return;
    }
    let b = bounds(nz, threads);
    let mut rest: [&mut [f64]; N] = outs.map(|a| &mut a[..plane * nz]);
    rayon::scope(|s| {
        for t in 0..b.len() - 1 {
            let len = plane * (b[t + 1] - b[t]);
            let mut heads: [&mut [f64]; N] = std::array::from_fn(|_| <&mut [f64]>::default());
            for (h, r) in heads.iter_mut().zip(rest.iter_mut()) {
                let (a, tail) = std::mem::take(r).split_at_mut(len);
                *h = a;
                *r = tail;
            }
            let f = &f;
            let (k0, k1) = (b[t], b[t + 1]);
            s.spawn(move |_| f(k0, k1, heads));
        }
    });
}

/// Runs `f(first, items)` on contiguous chunks of `items` (whole multiples of `unit`, the first
/// being unit number `first`), one per thread.
pub fn by_chunks<T: Send, F>(items: &mut [T], unit: usize, threads: usize, f: F)
where
    F: Fn(usize, &mut [T]) + Sync,
{
    let units = items.len() / unit.max(1);
    let threads = threads.min(items.len() / MIN_PER_THREAD);
    if threads <= 1 || units < 2 {
        f(0, items);
        return;
    }
    let b = bounds(units, threads);
    let mut rest = items;
    rayon::scope(|s| {
        for t in 0..b.len() - 1 {
            // The last chunk also takes a remainder shorter than a unit.
            let len = if t + 2 == b.len() { rest.len() } else { unit * (b[t + 1] - b[t]) };
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
            rest = tail;
            let f = &f;
            let first = b[t];
            s.spawn(move |_| f(first, head));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_split_covers_every_level_once_for_any_thread_count() {
        for threads in 1..6 {
            let (nz, plane) = (7, 3000);
            let mut a = vec![0.0; nz * plane + 2];
            let mut b = vec![0.0; nz * plane];
            by_levels(nz, plane, threads, [&mut a, &mut b], |k0, k1, [ca, cb]| {
                assert_eq!(ca.len(), plane * (k1 - k0));
                for (n, (x, y)) in ca.iter_mut().zip(cb.iter_mut()).enumerate() {
                    *x += (k0 * plane + n) as f64;
                    *y += 1.0;
                }
            });
            for n in 0..nz * plane {
                assert_eq!(a[n], n as f64);
                assert_eq!(b[n], 1.0);
            }
        }
    }
}
