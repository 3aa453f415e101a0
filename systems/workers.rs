//! The particle step's worker threads, for the contact forces and every pass over the grains
//! (see [`super::rows`]): a rayon pool kept from step to step, each pass's shares spawned in one
//! of its scopes.
//!
//! A run steps with its thread inside the pool ([`Workers::install`], as `Simulation::run`
//! does), so that the caller waits for the shares by taking work in the pool rather than asleep
//! outside it. Measured on the N = 10000 collapse and bed at 2 threads (two sittings,
//! docs/benchmarks/contacts.md): stepping inside the pool is within the machine's scatter of a
//! hand-written pool of spinning threads (collapse 4-5 % slower at the fastest of 3 and of 5
//! runs, bed 1 % slower and 21 % faster), while calling into the pool from outside it is 10-19 %
//! slower on the collapse.

use std::sync::Arc;

use super::contacts::ContactModel;
use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;

/// A pool for one pass's shares: the calling thread and [`Workers::len`] more.
#[derive(Resource, Default)]
pub struct Workers {
    pool: Option<Arc<rayon::ThreadPool>>,
}

impl Workers {
    /// A pool of `n` workers besides the calling thread (`n + 1` threads, so that a caller
    /// stepping inside it still has `n` others to hand shares to).
    pub fn new(n: usize) -> Self {
        if n == 0 {
            return Workers { pool: None };
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n + 1)
            .thread_name(|k| format!("saltus-step-{k}"))
            .build()
            .expect("the step's worker threads start");
        Workers { pool: Some(Arc::new(pool)) }
    }

    /// Workers besides the calling thread.
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.pool.as_ref().map_or(0, |p| p.current_num_threads() - 1)
    }

    /// Starts workers so that `threads` threads (this one and `threads - 1` workers) can share a
    /// pass. It never stops them: a pass with too few rows for every thread uses fewer, and the
    /// next pass finds them still there.
    pub fn ensure(&mut self, threads: usize) {
        if self.len() < threads.max(1) - 1 {
            *self = Workers::new(threads.max(1) - 1);
        }
    }

    /// Runs `f` on a thread of the pool (or here, without workers): passes called from it wait
    /// for their shares inside the pool.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(p) => p.install(f),
            None => f(),
        }
    }

    /// A handle to the pool, for stepping inside it while the world holds this resource.
    pub fn handle(&self) -> Workers {
        Workers { pool: self.pool.clone() }
    }

    /// Deals `items` in blocks of `block` round-robin into `sums.len()` lanes and runs
    /// `walk(lane, sum)` for each, on `threads` threads (this one and `threads - 1` workers,
    /// started here when their number changes): thread `j` walks lanes `j`, `j + threads`, ...
    /// Block `b` goes to lane `b % sums.len()` whatever the thread count, so with the lanes'
    /// sums added in lane order afterwards the result is the same to the bit on any number of
    /// threads up to the number of lanes.
    #[allow(clippy::type_complexity)]
    pub fn deal<T: Send, S: Send>(
        &mut self,
        items: &mut [T],
        block: usize,
        sums: &mut [S],
        threads: usize,
        walk: impl Fn(&mut [&mut [T]], &mut S) + Sync,
    ) {
        let mut b = 0;
        self.deal_stretches(
            items,
            |rest| {
                b += 1;
                (block.max(1).min(rest.len()), b - 1)
            },
            sums,
            threads,
            walk,
        );
    }

    /// Deals `items` into `sums.len()` lanes by stretches, as [`Self::deal`] does its blocks:
    /// `cut(rest)` gives the length (at least one) of the stretch that begins `rest` and a
    /// number that sends it to lane `number % sums.len()`. When the number follows from the
    /// stretch's own items (the contact list's grain groups), each item's lane does too, not
    /// where it stands in the list: a list holding more or fewer other items (a rank's, beside
    /// the whole scene's) sums each item in the same lane, in the same order.
    #[allow(clippy::type_complexity)]
    pub fn deal_stretches<T: Send, S: Send>(
        &mut self,
        mut items: &mut [T],
        mut cut: impl FnMut(&[T]) -> (usize, usize),
        sums: &mut [S],
        threads: usize,
        walk: impl Fn(&mut [&mut [T]], &mut S) + Sync,
    ) {
        let lanes = sums.len().max(1);
        let threads = threads.clamp(1, lanes);
        let mut shares: Vec<Vec<&mut [T]>> = (0..lanes).map(|_| Vec::new()).collect();
        while !items.is_empty() {
            let (len, number) = cut(items);
            let len = len.clamp(1, items.len());
            let (stretch, rest) = std::mem::take(&mut items).split_at_mut(len);
            shares[number % lanes].push(stretch);
            items = rest;
        }
        self.ensure(threads);
        let mut groups: Vec<Vec<(&mut Vec<&mut [T]>, &mut S)>> = (0..threads).map(|_| Vec::new()).collect();
        for (k, lane) in shares.iter_mut().zip(sums.iter_mut()).enumerate() {
            groups[k % threads].push(lane);
        }
        let walk = &walk;
        let mut groups = groups.into_iter();
        let Some(mine) = groups.next() else { return };
        let jobs = groups
            .map(|g| {
                Box::new(move || {
                    for (p, sum) in g {
                        walk(p, sum);
                    }
                }) as Box<dyn FnOnce() + Send + '_>
            })
            .collect();
        self.scope(jobs, || {
            for (p, sum) in mine {
                walk(p, sum);
            }
        });
    }

    /// Runs each of `jobs` on a worker (at most [`Self::len`] of them) and `mine` on this
    /// thread, and returns once all have finished; a panic in any of them is raised here after
    /// all have finished.
    pub fn scope<'a>(&self, jobs: Vec<Box<dyn FnOnce() + Send + 'a>>, mine: impl FnOnce()) {
        assert!(jobs.len() <= self.len(), "more jobs than workers");
        match &self.pool {
            Some(pool) => pool.in_place_scope(|s| {
                for job in jobs {
                    s.spawn(move |_| job());
                }
                mine();
            }),
            None => mine(),
        }
    }
}

/// The step's worker threads and the number of threads the case gives the step
/// (`contacts.threads`; one in a scene without contacts), for a system that shares a pass.
#[derive(SystemParam)]
pub struct StepThreads<'w> {
    model: Option<Res<'w, ContactModel>>,
    workers: ResMut<'w, Workers>,
}

impl StepThreads<'_> {
    /// The workers, started as the thread count needs, and that count.
    pub fn get(&mut self) -> (&mut Workers, usize) {
        let threads = self.model.as_ref().map_or(1, |m| m.threads);
        self.workers.ensure(threads);
        (&mut self.workers, threads)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::panic::{AssertUnwindSafe, catch_unwind};
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn every_job_runs_once_and_sees_the_callers_data() {
        let workers = Workers::new(3);
        let data: Vec<u64> = (1..=1000).collect();
        for round in 0..50u64 {
            let mut sums = [0u64; 4];
            let (mine, rest) = sums.split_first_mut().unwrap();
            let jobs: Vec<Box<dyn FnOnce() + Send + '_>> = rest
                .iter_mut()
                .enumerate()
                .map(|(k, s)| {
                    let data = &data;
                    Box::new(move || *s = data.iter().skip(k + 1).step_by(4).sum::<u64>() + round) as Box<_>
                })
                .collect();
            workers.scope(jobs, || *mine = data.iter().step_by(4).sum::<u64>() + round);
            assert_eq!(sums.iter().sum::<u64>(), 500_500 + 4 * round);
        }
    }

    #[test]
    fn dealt_blocks_are_each_walked_once_in_their_lane() {
        let mut workers = Workers::default();
        let mut items: Vec<u64> = (0..1003).collect();
        for (lanes, threads) in [(1, 1), (2, 1), (2, 2), (3, 2)] {
            let mut sums = vec![(0u64, 0usize); lanes];
            workers.deal(&mut items, 10, &mut sums, threads, |share, sum| {
                for chunk in share.iter_mut() {
                    for x in chunk.iter_mut() {
                        sum.0 += *x;
                        sum.1 += 1;
                        *x += 1;
                    }
                }
            });
            assert_eq!(workers.len(), threads - 1);
            assert_eq!(sums.iter().map(|s| s.1).sum::<usize>(), 1003);
            // Lane 0 holds blocks 0, n, 2n, ...: the first block's ten items and more.
            assert!(sums[0].1 >= 10 * (1003 / 10 / lanes));
        }
        // Every item was visited once per dealing.
        assert!(items.iter().enumerate().all(|(k, &x)| x == k as u64 + 4));
    }

    #[test]
    fn stretches_go_to_the_lane_their_own_number_names_whatever_else_the_list_holds() {
        // Items are numbered by tens; a stretch is a run of one number. The same items summed
        // from a list with others removed land in the same lanes, in the same order.
        let mut workers = Workers::default();
        let cut =
            |rest: &[u64]| (rest.iter().take_while(|&&x| x / 10 == rest[0] / 10).count(), (rest[0] / 10) as usize);
        let lanes_of = |workers: &mut Workers, items: &mut Vec<u64>, threads: usize| {
            let mut sums = vec![Vec::new(); 3];
            workers.deal_stretches(items, cut, &mut sums, threads, |share, seen: &mut Vec<u64>| {
                seen.extend(share.iter().flat_map(|s| s.iter().copied()));
            });
            sums
        };
        let mut all: Vec<u64> = (0..200).collect();
        let mut some: Vec<u64> = all.iter().copied().filter(|x| x % 7 != 3).collect();
        let whole = lanes_of(&mut workers, &mut all, 2);
        let part = lanes_of(&mut workers, &mut some, 1);
        for (w, p) in whole.iter().zip(&part) {
            assert_eq!(w.iter().copied().filter(|x| x % 7 != 3).collect::<Vec<_>>(), *p);
            assert!(w.iter().all(|x| (x / 10) as usize % 3 == (w[0] / 10) as usize % 3));
        }
        assert_eq!(whole.iter().map(Vec::len).sum::<usize>(), 200);
    }

    #[test]
    fn the_caller_waits_for_the_jobs_even_when_its_own_share_panics() {
        // The job writes into the caller's frame after the caller's share has already panicked;
        // if `scope` unwound without waiting, the write would come after the frame is gone and
        // the flag would still be unset when the unwind is caught.
        let workers = Workers::new(1);
        for _ in 0..5 {
            let written = AtomicBool::new(false);
            let outcome = catch_unwind(AssertUnwindSafe(|| {
                let jobs: Vec<Box<dyn FnOnce() + Send + '_>> = vec![Box::new(|| {
                    std::thread::sleep(std::time::Duration::from_millis(20));
                    written.store(true, Ordering::Release);
                })];
                workers.scope(jobs, || panic!("the caller's share fails"));
            }));
            assert!(outcome.is_err());
            assert!(written.load(Ordering::Acquire), "scope unwound before its job finished");
        }
    }

    #[test]
    fn a_panicking_job_is_reported_after_all_jobs_finished() {
        let workers = Workers::new(1);
        let finished = AtomicBool::new(false);
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let jobs: Vec<Box<dyn FnOnce() + Send + '_>> = vec![Box::new(|| panic!("job fails"))];
            workers.scope(jobs, || finished.store(true, Ordering::Release));
        }));
        assert!(outcome.is_err() && finished.load(Ordering::Acquire));
        // The worker survives its job's panic and takes the next one.
        let mut ran = false;
        let jobs: Vec<Box<dyn FnOnce() + Send + '_>> = vec![Box::new(|| ran = true)];
        workers.scope(jobs, || {});
        assert!(ran);
    }
}
