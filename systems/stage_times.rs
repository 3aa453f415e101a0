//! Where a step's time goes, when a benchmark asks (the resource is absent otherwise).

use bevy_ecs::prelude::*;
use std::time::Instant;

/// Seconds spent per stage since the resource was inserted.
#[derive(Resource, Clone, Debug, Default)]
pub struct StageTimes {
    pub sync: f64,
    pub detect: f64,
    pub forces: f64,
    pub integrate: f64,
    first: Option<StartedAt>,
}

#[derive(Clone, Copy, Debug)]
struct StartedAt(Instant);

impl StageTimes {
    /// Wall seconds since the first stage was timed.
    pub fn total(&self) -> f64 {
        self.first.map_or(0.0, |f| f.0.elapsed().as_secs_f64())
    }
}

/// Starts a stage's clock (call at the start of a timed system).
pub fn start(t: &mut Option<ResMut<StageTimes>>) -> Option<Instant> {
    t.as_deref_mut().map(|t| {
        let now = Instant::now();
        t.first.get_or_insert(StartedAt(now));
        now
    })
}

/// Adds the time since `begun` to the stage chosen by `field`.
pub fn stop(t: &mut Option<ResMut<StageTimes>>, begun: Option<Instant>, field: fn(&mut StageTimes) -> &mut f64) {
    if let (Some(t), Some(b)) = (t.as_deref_mut(), begun) {
        *field(t) += b.elapsed().as_secs_f64();
    }
}

/// Wall seconds spent in each stage of the particle step ([`StepSet`](super::step_set::StepSet),
/// in schedule order), when a benchmark asks for them ([`time_stages`]).
#[derive(Resource, Clone, Debug, Default)]
pub struct StageSplit {
    /// Seconds per stage, in the order of [`STAGES`].
    pub seconds: [f64; 7],
    lap: Option<Instant>,
}

/// The stages' names, in schedule order.
pub const STAGES: [&str; 7] = ["clear", "sample fluid", "contacts", "forces", "integrate", "fluid", "finish"];

impl StageSplit {
    /// Closes the current lap into stage `k` (a stage's time runs from the end of the one before).
    fn lap(&mut self, k: Option<usize>) {
        let now = Instant::now();
        if let (Some(k), Some(last)) = (k, self.lap) {
            self.seconds[k] += (now - last).as_secs_f64();
        }
        self.lap = Some(now);
    }

    /// Seconds in all stages.
    pub fn total(&self) -> f64 {
        self.seconds.iter().sum()
    }
}

/// Adds to `schedule` (the particle step) a clock at the start of the step and after each
/// stage, and inserts the [`StageSplit`] they add into. Costs a clock reading per stage per step.
pub fn time_stages(world: &mut World, schedule: &mut Schedule) {
    use super::step_set::StepSet::*;
    world.insert_resource(StageSplit::default());
    let sets = [Clear, SampleFluid, Contacts, Forces, Integrate, Fluid, Finish];
    schedule.add_systems((|mut t: ResMut<StageSplit>| t.lap(None)).before(Clear));
    for (k, set) in sets.into_iter().enumerate() {
        let lap = move |mut t: ResMut<StageSplit>| t.lap(Some(k));
        match sets.get(k + 1) {
            Some(next) => schedule.add_systems(lap.after(set).before(*next)),
            None => schedule.add_systems(lap.after(set)),
        };
    }
}
