//! Passes over the grains shared among the step's threads. A pass's table (the slices of one
//! bevy table's components, and the per-grain arrays the pass writes) is cut into contiguous
//! runs of rows, one run per thread. Each row is computed on its own, so every cut gives the
//! same bits as one thread.

use super::components::ParticleId;
use super::workers::Workers;

/// Fewer grains than this per thread, and a pass stays on this thread: handing a share to a
/// worker costs about a microsecond, a grain's row a few nanoseconds.
pub const MIN_ROWS_PER_THREAD: usize = 1024;

/// Why a grain query iterates table by table (`Query::contiguous_iter_mut`) without failing:
/// every grain component is stored in tables.
pub const TABLES: &str = "grain components are stored in tables";

/// Fewer grains than this per thread, and a pass whose row costs tens of nanoseconds or more (a
/// fluid force, the drag's implicit update) stays on this thread.
pub const MIN_HEAVY_ROWS_PER_THREAD: usize = 128;

/// Threads a pass over `n` rows uses, of the `threads` the case allows.
pub fn threads_for(n: usize, threads: usize) -> usize {
    threads.min(n / MIN_ROWS_PER_THREAD).max(1)
}

/// Threads a pass over `n` rows of tens of nanoseconds each or more uses, of `threads`.
pub fn threads_for_heavy(n: usize, threads: usize) -> usize {
    threads.min(n / MIN_HEAVY_ROWS_PER_THREAD).max(1)
}

/// A table that can be cut in two at a row: a slice, an optional one, or a tuple of them (all
/// of one length).
pub trait Rows: Sized + Send {
    /// The rows before `at`, and the rest.
    fn cut(self, at: usize) -> (Self, Self);
}

impl<T: Sync> Rows for &[T] {
    fn cut(self, at: usize) -> (Self, Self) {
        self.split_at(at)
    }
}

impl<T: Send> Rows for &mut [T] {
    fn cut(self, at: usize) -> (Self, Self) {
        self.split_at_mut(at)
    }
}

impl<R: Rows> Rows for Option<R> {
    fn cut(self, at: usize) -> (Self, Self) {
        match self {
            Some(r) => {
                let (a, b) = r.cut(at);
                (Some(a), Some(b))
            }
            None => (None, None),
        }
    }
}

macro_rules! rows_of_tuple {
    ($($t:ident),+) => {
        impl<$($t: Rows),+> Rows for ($($t,)+) {
            #[allow(non_snake_case)]
            fn cut(self, at: usize) -> (Self, Self) {
                let ($($t,)+) = self;
                $(let $t = $t.cut(at);)+
                (($($t.0,)+), ($($t.1,)+))
            }
        }
    };
}
rows_of_tuple!(A, B);
rows_of_tuple!(A, B, C);
rows_of_tuple!(A, B, C, D);
rows_of_tuple!(A, B, C, D, E);
rows_of_tuple!(A, B, C, D, E, F);
rows_of_tuple!(A, B, C, D, E, F, G);
rows_of_tuple!(A, B, C, D, E, F, G, H);
rows_of_tuple!(A, B, C, D, E, F, G, H, I);

impl Rows for std::ops::Range<usize> {
    fn cut(self, at: usize) -> (Self, Self) {
        let mid = self.start + at;
        (self.start..mid, mid..self.end)
    }
}

impl<R: Rows> Rows for Vec<R> {
    fn cut(self, at: usize) -> (Self, Self) {
        self.into_iter().map(|r| r.cut(at)).unzip()
    }
}

/// The first id of `ids` when they are `first, first + 1, ...`: arrays by id can then be cut
/// with the table (a pass over grains by id takes its share of them without a scatter).
pub fn id_range(ids: &[ParticleId]) -> Option<usize> {
    let first = ids.first()?.0 as usize;
    ids.iter().enumerate().all(|(k, id)| id.0 as usize == first + k).then_some(first)
}

impl Workers {
    /// Runs `f(share, first_row)` on contiguous shares of `table` (`n` rows), one per thread on
    /// `threads` threads (this one takes the first; the workers must have been started, see
    /// [`Workers::ensure`]), and returns the shares' results in row order.
    pub fn rows<T: Rows, R: Send>(
        &self,
        table: T,
        n: usize,
        threads: usize,
        f: impl Fn(T, usize) -> R + Sync,
    ) -> Vec<R> {
        let k = threads.clamp(1, self.len() + 1).min(n.max(1));
        if k == 1 {
            return vec![f(table, 0)];
        }
        let step = n.div_ceil(k);
        let mut shares = Vec::with_capacity(k);
        let (mut rest, mut first) = (table, 0);
        while first + step < n {
            let (a, b) = rest.cut(step);
            shares.push((a, first));
            (rest, first) = (b, first + step);
        }
        shares.push((rest, first));
        let mut out: Vec<Option<R>> = shares.iter().map(|_| None).collect();
        let f = &f;
        let (mine_out, theirs_out) = out.split_first_mut().expect("one share at least");
        let mut shares = shares.into_iter();
        let (mine, mine_first) = shares.next().expect("one share at least");
        let jobs = shares
            .zip(theirs_out.iter_mut())
            .map(|((share, first), slot)| {
                Box::new(move || *slot = Some(f(share, first))) as Box<dyn FnOnce() + Send + '_>
            })
            .collect();
        self.scope(jobs, || *mine_out = Some(f(mine, mine_first)));
        out.into_iter().map(|r| r.expect("every share ran")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_cover_every_row_once_in_order_on_any_thread_count() {
        let n = 10_007;
        let input: Vec<f64> = (0..n).map(|k| k as f64 * 0.5).collect();
        let mut workers = Workers::default();
        let mut reference = None;
        for threads in [1, 2, 3, 4] {
            workers.ensure(threads);
            let mut out = vec![0.0; n];
            let mut flags: Vec<Option<u8>> = vec![Some(0); n];
            let firsts = workers.rows((&input[..], &mut out[..], &mut flags[..]), n, threads, |(a, b, c), first| {
                for (k, (x, y)) in a.iter().zip(b.iter_mut()).enumerate() {
                    *y = x.sqrt() + (first + k) as f64;
                }
                for f in c.iter_mut() {
                    *f = f.map(|v| v + 1);
                }
                (first, a.len())
            });
            assert_eq!(firsts.len(), threads);
            // The shares are contiguous, in order, and cover the table.
            let mut next = 0;
            for (first, len) in firsts {
                assert_eq!(first, next);
                next += len;
            }
            assert_eq!(next, n);
            assert!(flags.iter().all(|f| *f == Some(1)));
            match &reference {
                None => reference = Some(out),
                Some(r) => assert_eq!(r, &out, "{threads} threads differ from one"),
            }
        }
    }

    #[test]
    fn an_id_range_is_found_only_for_consecutive_ids_in_order() {
        let ids = |v: &[u32]| v.iter().map(|&k| ParticleId(k)).collect::<Vec<_>>();
        assert_eq!(id_range(&ids(&[4, 5, 6, 7])), Some(4));
        assert_eq!(id_range(&ids(&[4, 6, 5, 7])), None);
        assert_eq!(id_range(&ids(&[4, 5, 9])), None);
        assert_eq!(id_range(&ids(&[])), None);
    }
}
