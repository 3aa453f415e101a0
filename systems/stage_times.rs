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
