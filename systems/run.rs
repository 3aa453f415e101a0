//! The run loop. It reads like the algorithm: record the initial state, then step, check, and
//! record at the output interval until the end time.

use super::components::{ParticleId, Position, Spin, Velocity};
use super::contacts::ContactModel;
use super::recorder::{Recorder, record_frame};
use super::resources::{Clock, Fault, FaultKind};
use super::schedule::particle_step;
use super::spawn::populate;
use super::workers::Workers;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::ScheduleLabel;
use saltus_kernels::math::Vec3;
use saltus_scene::case::Case;
use std::path::{Path, PathBuf};

/// One particle's state, as read back from the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleSnapshot {
    pub id: u32,
    /// [m]
    pub position: Vec3,
    /// [m/s]
    pub velocity: Vec3,
    /// [rad/s]
    pub spin: Vec3,
}

/// Where a run stands, for progress display.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub step: u64,
    pub steps: u64,
    /// Simulated time [s].
    pub time: f64,
}

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct Summary {
    pub steps: u64,
    /// Simulated time reached [s].
    pub time: f64,
    pub frames: u32,
    pub output: Option<PathBuf>,
    pub particles: Vec<ParticleSnapshot>,
    /// Files written beside the output (saltation statistics, the last snapshot).
    pub written: Vec<PathBuf>,
}

/// Why a run did not reach its end time.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// An input the case names could not be used (a file changed or removed since validation).
    Input(String),
    /// The run stopped on `fault` (an output that could not be written is one); `output` is the
    /// file holding what was recorded up to it, closed and readable.
    Stopped { fault: FaultKind, output: Option<PathBuf> },
}

impl RunError {
    fn output(e: String) -> RunError {
        RunError::Stopped { fault: FaultKind::Output(e), output: None }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Input(e) => write!(f, "input error: {e}"),
            RunError::Stopped { fault, output } => {
                write!(f, "{fault}")?;
                match (fault, output) {
                    (FaultKind::Output(_), _) | (_, None) => Ok(()),
                    (FaultKind::Interrupted { .. }, Some(p)) => {
                        write!(f, "; the output up to it is complete in {}", p.display())
                    }
                    (_, Some(p)) => write!(f, "; frames up to the previous output time are in {}", p.display()),
                }
            }
        }
    }
}

impl std::error::Error for RunError {}

#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
struct Output;

/// A case turned into a world and its schedules.
pub struct Simulation {
    world: World,
    step: Schedule,
    output: Option<Schedule>,
    steps: u64,
    /// Set from outside (a signal handler) to stop the run at the end of the current step.
    interrupt: Option<&'static std::sync::atomic::AtomicBool>,
    /// The case's digest, which snapshots carry.
    digest: u64,
    checkpoints: Option<Checkpoints>,
}

/// Where and how often snapshots are written.
struct Checkpoints {
    /// Simulated time between snapshots [s].
    every: f64,
    path: PathBuf,
    /// The next snapshot's number: snapshot k is due at k * every, counted from the start of
    /// the run this one continues, if any.
    next: u64,
}

impl Simulation {
    /// Builds the world of `case`. With `output` set, frames are recorded to that MCAP file;
    /// `case_text` is attached to it so the file says how it was made.
    pub fn new(case: &Case, output: Option<(&Path, &str)>) -> Result<Simulation, RunError> {
        let mut world = World::new();
        populate(&mut world, case).map_err(RunError::Input)?;
        let output = match output {
            Some((path, case_text)) => {
                let flow =
                    case.fluid.les.as_ref().filter(|_| case.fluid.kind == saltus_scene::case::FluidKind::Les).map(
                        |l| super::recorder::FlowOutput {
                            colour_top: super::recorder::colour_top(
                                l.bulk_velocity,
                                l.friction_velocity,
                                l.size[2],
                                case.fluid.nu(),
                            ),
                            field_interval: l.field_interval,
                        },
                    );
                let rec = Recorder::create(path, case.time.output_interval, &case.name, case_text, flow)
                    .map_err(RunError::output)?;
                // The diagnostics count contacts and airborne grains from the contact tally.
                if case.contacts.is_some() && !world.contains_resource::<super::contacts::ContactTally>() {
                    world.init_resource::<super::contacts::ContactTally>();
                }
                world.insert_resource(rec);
                let mut s = Schedule::new(Output);
                s.add_systems(record_frame);
                Some(s)
            }
            None => None,
        };
        Ok(Simulation {
            world,
            step: particle_step(case),
            output,
            steps: case.step_count(),
            interrupt: None,
            digest: super::checkpoint::case_digest(case),
            checkpoints: None,
        })
    }

    /// Builds the world of `case` and continues it from the snapshot file `snapshot`, written
    /// by a run of the same case (its end time aside); frames go to `output` as in [`new`],
    /// numbered after the ones the first run recorded.
    ///
    /// [`new`]: Simulation::new
    pub fn resume(case: &Case, snapshot: &Path, output: Option<(&Path, &str)>) -> Result<Simulation, RunError> {
        let refuse = |e: String| RunError::Input(format!("--resume {}: {e}", snapshot.display()));
        if let Some(why) = super::checkpoint::unsupported(case) {
            return Err(refuse(format!("cannot resume {why}")));
        }
        let bytes = std::fs::read(snapshot).map_err(|e| refuse(e.to_string()))?;
        // Checked before the output file is created, so a wrong snapshot costs nothing.
        let accepted = super::checkpoint::accepted_digests(case);
        let body = super::checkpoint::checked_body(&bytes, accepted).map_err(refuse)?;
        let (step, time) = super::checkpoint::clock_of(body).map_err(refuse)?;
        if step >= case.step_count() {
            return Err(refuse(format!(
                "the snapshot is at t = {time:.6e} s (step {step}), not before time.end = {:.6e} s: nothing to continue (raise time.end or --end)",
                case.time.end
            )));
        }
        let mut sim = Simulation::new(case, output)?;
        let frames = super::checkpoint::restore(&mut sim.world, &bytes, accepted).map_err(refuse)?;
        if let Some(mut rec) = sim.world.get_resource_mut::<Recorder>() {
            (rec.frames, rec.field_frames) = frames;
        }
        Ok(sim)
    }

    /// Writes a snapshot to `path` every `every` [s] of simulated time, at the first fluid-step
    /// boundary at or after each multiple of it (replacing the last one).
    pub fn checkpoint_every(&mut self, every: f64, path: PathBuf, case: &Case) -> Result<(), RunError> {
        if let Some(why) = super::checkpoint::unsupported(case) {
            return Err(RunError::Input(format!("--checkpoint-every: cannot checkpoint {why}")));
        }
        let clock = self.clock();
        // The first due after the start: a continuation does not rewrite the one it began from.
        let next = ((clock.time + 0.5 * clock.dt) / every).floor() as u64 + 1;
        self.checkpoints = Some(Checkpoints { every, path, next });
        Ok(())
    }

    /// Writes the snapshot if one is due; its path, when written.
    fn checkpoint_if_due(&mut self) -> Result<Option<PathBuf>, String> {
        let Some(c) = &self.checkpoints else { return Ok(None) };
        let clock = *self.world.resource::<Clock>();
        if !clock.step.is_multiple_of(clock.fluid_every) || clock.time + 0.5 * clock.dt < c.next as f64 * c.every {
            return Ok(None);
        }
        let path = c.path.clone();
        super::checkpoint::save(&mut self.world, self.digest, &path)?;
        let c = self.checkpoints.as_mut().expect("checked above");
        while c.next as f64 * c.every <= clock.time + 0.5 * clock.dt {
            c.next += 1;
        }
        Ok(Some(path))
    }

    /// On an interrupt with checkpoints on: steps on to the end of the current fluid interval (at
    /// most `dem_substeps - 1` DEM steps), recording frames as they fall due, and writes the
    /// snapshot there, so that the interrupted run can be resumed. Returns its path (None
    /// without checkpoints); a fault on the way is returned instead.
    fn finish_interval(&mut self) -> Result<Option<PathBuf>, FaultKind> {
        let Some(path) = self.checkpoints.as_ref().map(|c| c.path.clone()) else { return Ok(None) };
        while !self.clock().step.is_multiple_of(self.clock().fluid_every) && self.clock().step < self.steps {
            self.step.run(&mut self.world);
            if let Some(fault) = self.fault() {
                return Err(fault);
            }
            self.record_if_due();
            if let Some(fault) = self.fault() {
                return Err(fault);
            }
        }
        if !self.clock().step.is_multiple_of(self.clock().fluid_every) {
            return Ok(None);
        }
        super::checkpoint::save(&mut self.world, self.digest, &path).map_err(FaultKind::Output)?;
        Ok(Some(path))
    }

    /// Writes a snapshot of the simulation as it stands to `path` (at a fluid-step boundary).
    pub fn save_snapshot(&mut self, path: &Path) -> Result<(), String> {
        let clock = self.clock();
        if !clock.step.is_multiple_of(clock.fluid_every) {
            return Err(format!("step {} is inside a fluid step of {} DEM steps", clock.step, clock.fluid_every));
        }
        super::checkpoint::save(&mut self.world, self.digest, path)
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// Times each stage of the step from now on, into the world's
    /// [`StageSplit`](super::stage_times::StageSplit) (for benchmarks).
    pub fn time_stages(&mut self) {
        super::stage_times::time_stages(&mut self.world, &mut self.step);
    }

    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    pub fn clock(&self) -> Clock {
        *self.world.resource::<Clock>()
    }

    /// Steps this run takes to reach its end time.
    pub fn total_steps(&self) -> u64 {
        self.steps
    }

    /// Names of the systems in the step schedule, in execution order.
    pub fn system_names(&mut self) -> Vec<String> {
        self.step.initialize(&mut self.world).expect("the step schedule builds");
        let mut names: Vec<String> = self
            .step
            .systems()
            .expect("initialized")
            .map(|(_, sys)| {
                let full = sys.name().to_string();
                // `hertz_mindlin_system::<CellList>` is named after the function, not its detector.
                let plain = full.split('<').next().unwrap_or(&full).trim_end_matches("::");
                plain.rsplit("::").next().unwrap_or(plain).to_string()
            })
            .collect();
        names.dedup();
        names
    }

    /// Every particle's state, sorted by id.
    pub fn particles(&mut self) -> Vec<ParticleSnapshot> {
        let mut q = self.world.query::<(&ParticleId, &Position, &Velocity, &Spin)>();
        let mut out: Vec<_> = q
            .iter(&self.world)
            .map(|(id, x, u, w)| ParticleSnapshot { id: id.0, position: x.0, velocity: u.0, spin: w.0 })
            .collect();
        out.sort_unstable_by_key(|p| p.id);
        out
    }

    /// Closes the output file, if any, and returns its path: the end of a run stepped from
    /// outside [`Self::run`] (over MPI ranks, rank 0's).
    pub fn finish_output(&mut self) -> Result<Option<PathBuf>, String> {
        let Some(mut rec) = self.world.get_resource_mut::<Recorder>() else { return Ok(None) };
        rec.finish()?;
        Ok(Some(rec.path().to_path_buf()))
    }

    /// Writes the resolved flow's field and mean profiles the case asked for, unless the flow
    /// itself went unstable (`flow_faulted`), and measures the near-bed flow of the statistics
    /// from the profiles: at the end of a run, even one a particle fault stopped, since they
    /// are what was reached. Over MPI ranks, rank 0's, once the flow is gathered.
    pub fn finish_flow(&mut self, flow_faulted: bool) -> Result<(), String> {
        if let Some(les) = self.world.get_resource::<super::les_flow::LesFlow>()
            && !flow_faulted
        {
            les.write_outputs()?;
        }
        let profile = self.world.get_resource::<super::les_flow::LesFlow>().and_then(|les| {
            let m = les.statistics.means(&les.flow)?;
            Some((m.z, m.u, les.flow.grid.z_faces.last().copied().unwrap_or(0.0)))
        });
        if let (Some((z, u, h)), Some(mut stats)) =
            (profile, self.world.get_resource_mut::<super::statistics::Saltation>())
        {
            stats.measure_near_bed(&z, &u, h);
        }
        Ok(())
    }

    /// Records what the recorder has due at the clock's time, if anything: for a run stepped
    /// from outside [`Self::run`].
    pub fn record_if_due(&mut self) {
        if let Some(s) = &mut self.output {
            let clock = *self.world.resource::<Clock>();
            if self.world.resource::<Recorder>().due(clock.time, clock.dt) {
                s.run(&mut self.world);
            }
        }
    }

    fn fault(&self) -> Option<FaultKind> {
        self.world.resource::<Fault>().0.clone()
    }

    /// Takes one particle step (no recording); returns the fault it raised, if any.
    pub fn step_once(&mut self) -> Option<FaultKind> {
        self.step.run(&mut self.world);
        self.fault()
    }

    /// Stops `run` at the end of the step during which `flag` becomes true, closing the output
    /// as at the end.
    pub fn stop_when(&mut self, flag: &'static std::sync::atomic::AtomicBool) {
        self.interrupt = Some(flag);
    }

    /// Runs `f` with this thread inside the particle step's worker pool (started for
    /// `contacts.threads`), so that each pass waits for its shares inside the pool
    /// (`systems/workers.rs`); without contact threads, here.
    pub fn in_step_pool<R: Send>(&mut self, f: impl FnOnce(&mut Self) -> R + Send) -> R {
        let threads = self.world.get_resource::<ContactModel>().map_or(1, |m| m.threads);
        let pool = {
            let mut workers = self.world.get_resource_or_insert_with(Workers::default);
            workers.ensure(threads);
            workers.handle()
        };
        pool.install(|| f(self))
    }

    /// Runs to the end time, calling `progress` now and then, and closes the output.
    pub fn run(&mut self, progress: impl FnMut(Progress) + Send) -> Result<Summary, RunError> {
        self.in_step_pool(|sim| sim.run_here(progress))
    }

    fn run_here(&mut self, mut progress: impl FnMut(Progress)) -> Result<Summary, RunError> {
        let began = std::time::Instant::now();
        self.record_if_due();
        let report_every = (self.steps / 1000).max(1);
        let mut outcome = Ok(());
        let mut snapshot = None;
        while self.clock().step < self.steps {
            self.step.run(&mut self.world);
            if let Some(fault) = self.fault() {
                outcome = Err(fault);
                break;
            }
            self.record_if_due();
            if let Some(fault) = self.fault() {
                outcome = Err(fault);
                break;
            }
            match self.checkpoint_if_due() {
                Ok(Some(p)) => snapshot = Some(p),
                Ok(None) => {}
                Err(e) => {
                    outcome = Err(FaultKind::Output(e));
                    break;
                }
            }
            let clock = self.clock();
            if self.interrupt.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) {
                outcome = Err(match self.finish_interval() {
                    Ok(written) => {
                        let clock = self.clock();
                        FaultKind::Interrupted { step: clock.step, time: clock.time, snapshot: written }
                    }
                    Err(fault) => fault,
                });
                break;
            }
            if clock.step.is_multiple_of(report_every) || clock.step == self.steps {
                progress(Progress { step: clock.step, steps: self.steps, time: clock.time });
            }
        }
        let path = self.world.get_resource::<Recorder>().map(|r| r.path().to_path_buf());
        if let Some(mut rec) = self.world.get_resource_mut::<Recorder>() {
            rec.finish().map_err(RunError::output)?;
        }
        self.finish_flow(matches!(outcome, Err(FaultKind::FluidUnstable { .. }))).map_err(RunError::output)?;
        // Statistics too: a run stopped by a fault leaves what it measured up to the fault.
        let mut written = Vec::new();
        if let (Some(stats), Some(p)) = (self.world.get_resource::<super::statistics::Saltation>(), &path) {
            written = stats.write(p, began.elapsed().as_secs_f64()).map_err(RunError::output)?;
        }
        written.extend(snapshot);
        match outcome {
            Err(fault) => Err(RunError::Stopped { fault, output: path }),
            Ok(()) => {
                let frames = self.world.get_resource::<Recorder>().map_or(0, |r| r.frames);
                let clock = self.clock();
                Ok(Summary {
                    steps: clock.step,
                    time: clock.time,
                    frames,
                    output: path,
                    particles: self.particles(),
                    written,
                })
            }
        }
    }
}
