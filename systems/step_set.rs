//! The ordered stages of one particle step, which every system of the step is placed in.

use bevy_ecs::prelude::*;

/// Stages of one particle step, run in this order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StepSet {
    /// Zero the force and torque accumulators.
    Clear,
    /// Sample the fluid at the particles.
    SampleFluid,
    /// Detect contacts and add their forces.
    Contacts,
    /// Each enabled force adds its contribution.
    Forces,
    /// Advance velocities, positions and spins.
    Integrate,
    /// Return the grains' reactions to the resolved flow and advance it at the interval's end.
    Fluid,
    /// Advance the clock and check the new state.
    Finish,
}
