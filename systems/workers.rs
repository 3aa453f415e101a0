//! Worker threads kept from step to step for the particle step's shares: the contact forces and
//! every pass over the grains (see [`super::rows`]).
//!
//! On the 2-core machine the benchmark ran on, starting a thread for each step's share cost about
//! 100 us, and a worker asleep between steps woke 70 to 140 us after its job was sent and then
//! ran its share slower than this thread ran the same work; a share lasts a few hundred us. So
//! the threads are started once, and a worker spins waiting for its next job for up to `SPIN`
//! (longer than a step of 50000 grains takes) before it sleeps on its channel: it then starts a
//! job within a microsecond, at the price of keeping its core busy while the step runs. The
//! calling thread spins too while it waits for the shares to finish.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Sender, channel};
use std::thread::JoinHandle;

use super::contacts::ContactModel;
use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;

/// How long a worker spins waiting for its next job before it sleeps: a run that stops stepping
/// (or has too few candidates for two threads) gives its cores back after this.
const SPIN: std::time::Duration = std::time::Duration::from_millis(2);

/// A job borrowing from the caller's frame, passed to a worker as if it did not (see `scope`).
type Job = Box<dyn FnOnce() + Send + 'static>;

/// How many jobs are still running, and whether one panicked.
#[derive(Default)]
struct Latch {
    pending: AtomicUsize,
    panicked: AtomicBool,
}

struct Worker {
    tasks: Sender<(Job, Arc<Latch>)>,
    handle: Option<JoinHandle<()>>,
}

/// Threads that run jobs handed to them by [`Workers::scope`], one set for the whole step, so
/// that a worker still spinning after one pass takes the next pass's share at once.
#[derive(Resource, Default)]
pub struct Workers {
    threads: Vec<Worker>,
}

impl Workers {
    /// `n` sleeping worker threads.
    pub fn new(n: usize) -> Self {
        let threads = (0..n)
            .map(|k| {
                let (tasks, inbox) = channel::<(Job, Arc<Latch>)>();
                let handle = std::thread::Builder::new()
                    .name(format!("saltus-step-{k}"))
                    .spawn(move || {
                        loop {
                            let spin_from = std::time::Instant::now();
                            let next = loop {
                                match inbox.try_recv() {
                                    Ok(t) => break Some(t),
                                    Err(std::sync::mpsc::TryRecvError::Disconnected) => break None,
                                    Err(_) if spin_from.elapsed() < SPIN => std::hint::spin_loop(),
                                    Err(_) => break inbox.recv().ok(),
                                }
                            };
                            let Some((job, latch)) = next else { break };
                            if catch_unwind(AssertUnwindSafe(job)).is_err() {
                                latch.panicked.store(true, Ordering::Release);
                            }
                            latch.pending.fetch_sub(1, Ordering::AcqRel);
                        }
                    })
                    .expect("a worker thread starts");
                Worker { tasks, handle: Some(handle) }
            })
            .collect();
        Workers { threads }
    }

    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.threads.len()
    }

    /// Starts workers so that `threads` threads (this one and `threads - 1` workers) can share a
    /// pass. It never stops them: a pass with too few rows for every thread uses fewer, and the
    /// next pass finds them still there.
    pub fn ensure(&mut self, threads: usize) {
        if self.len() < threads.max(1) - 1 {
            *self = Workers::new(threads.max(1) - 1);
        }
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
        let lanes = sums.len().max(1);
        let threads = threads.clamp(1, lanes);
        let mut shares: Vec<Vec<&mut [T]>> = (0..lanes).map(|_| Vec::new()).collect();
        for (b, chunk) in items.chunks_mut(block.max(1)).enumerate() {
            shares[b % lanes].push(chunk);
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

    /// Runs each of `jobs` on a worker of its own (at most [`Self::len`] of them) and `mine` on
    /// this thread, and returns once all have finished.
    pub fn scope<'a>(&self, jobs: Vec<Box<dyn FnOnce() + Send + 'a>>, mine: impl FnOnce()) {
        assert!(jobs.len() <= self.threads.len(), "more jobs than workers");
        let latch = Arc::new(Latch::default());
        latch.pending.store(jobs.len(), Ordering::Release);
        // Waits for every job when dropped, so that even if `mine` panics this frame (which the
        // jobs borrow from) outlives them.
        let _wait = WaitFor(&latch);
        for (job, worker) in jobs.into_iter().zip(&self.threads) {
            // SAFETY: the job borrows data of lifetime 'a, which outlives this call. `_wait`
            // keeps this call from returning or unwinding until `pending` is zero, and a worker
            // decrements it only after the job has returned (or panicked, caught) and been
            // dropped with its borrows; a job that could not be sent is run here before the
            // count moves. So no borrow is used after this call ends, on any path (tested:
            // `the_caller_waits_for_the_jobs_even_when_its_own_share_panics`). The transmute only
            // erases the lifetime; the layout of the two box types is the same.
            let job: Job = unsafe { std::mem::transmute::<Box<dyn FnOnce() + Send + 'a>, Job>(job) };
            if let Err(returned) = worker.tasks.send((job, latch.clone())) {
                // The worker is gone: run its job here instead.
                let (job, latch) = returned.0;
                job();
                latch.pending.fetch_sub(1, Ordering::AcqRel);
            }
        }
        mine();
        drop(_wait);
        assert!(!latch.panicked.load(Ordering::Acquire), "a worker of the particle step panicked");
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

struct WaitFor<'l>(&'l Latch);

impl Drop for WaitFor<'_> {
    fn drop(&mut self) {
        let mut spins = 0u32;
        while self.0.pending.load(Ordering::Acquire) > 0 {
            spins += 1;
            if spins < 1 << 20 {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        for w in &mut self.threads {
            // Closing the channel ends the worker's loop.
            let (closed, _) = channel();
            drop(std::mem::replace(&mut w.tasks, closed));
            if let Some(h) = w.handle.take() {
                let _ = h.join();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
