//! Multi-rate coupling (`time.coupling_substeps` > 1), as CFD–DEM codes couple: the fluid forces
//! that a grain's own motion within a collision barely changes are evaluated once per coupling
//! interval and held over its DEM steps. What does change within a collision stays exact at
//! every step: the drag's dependence on the grain's velocity (implicit, with the drag
//! coefficient of the interval's first step: see `integrate_particles`), the added mass's
//! inertia, and every force whose model says it needs every step (the Basset history).
//!
//! At an interval's first step the forces add into the [`Force`] accumulator exactly as they do
//! when nothing is held, with the contact force set aside first, so that their sum is known on
//! its own; at every later step of the interval that sum is added to the new contact force.
//! Either way a step's force is `contact + (F_1 + F_2 + ...)` summed in the same order, so the
//! interval's first step and its held steps agree to the bit.

use crate::components::{FluidReaction, Force, Moving};
use crate::resources::Clock;
use bevy_ecs::prelude::*;
use saltus_kernels::math::Vec3;

/// The fluid forces a moving grain holds over the coupling interval. Present only with
/// `time.coupling_substeps` > 1.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct HeldForce {
    /// What the accumulator held before the fluid forces at the interval's first step (the
    /// contact force) [N].
    pub before: Vec3,
    /// Sum of the held fluid forces [N].
    pub force: Vec3,
    /// Their part returned to a two-way coupled flow [N].
    pub reactive: Vec3,
}

/// Whether this step starts a coupling interval.
pub fn coupling_due(clock: Res<Clock>) -> bool {
    clock.coupling_due()
}

/// Whether this step is inside a coupling interval, holding the forces of its first step.
pub fn coupling_held(clock: Res<Clock>) -> bool {
    !clock.coupling_due()
}

/// At an interval's first step, sets the contact force aside, so that the held forces sum from
/// zero. (The reactive sums were cleared with the step.)
pub fn set_contact_aside(mut q: Query<(&mut Force, &mut HeldForce), Moving>) {
    for (mut f, mut held) in &mut q {
        let f = &mut f.bypass_change_detection().0;
        held.bypass_change_detection().before = *f;
        *f = Vec3::zeros();
    }
}

/// At an interval's first step, keeps the held forces' sum and adds the contact force back.
pub fn hold_forces(mut q: Query<(&mut Force, &mut HeldForce, Option<&FluidReaction>), Moving>) {
    for (mut f, mut held, reaction) in &mut q {
        let (f, held) = (&mut f.bypass_change_detection().0, held.bypass_change_detection());
        held.force = *f;
        held.reactive = reaction.map_or(Vec3::zeros(), |r| r.reactive);
        *f = held.before + held.force;
    }
}

/// At a later step of the interval, adds the held forces to the contact force.
pub fn apply_held_forces(mut q: Query<(&mut Force, &HeldForce, Option<&mut FluidReaction>), Moving>) {
    for (mut f, held, reaction) in &mut q {
        let f = &mut f.bypass_change_detection().0;
        *f = *f + held.force;
        if let Some(mut r) = reaction {
            r.bypass_change_detection().reactive += held.reactive;
        }
    }
}

saltus_kernels::persist_fields!(HeldForce { before, force, reactive });
