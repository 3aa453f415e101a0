//! One system per fluid force, each adding into the [`Force`](super::components::Force)
//! accumulator (or, for drag, preparing the implicit coefficient).

mod added_mass;
mod buoyancy_gravity;
mod drag;

pub use added_mass::added_mass_force;
pub use buoyancy_gravity::buoyancy_gravity_force;
pub use drag::drag_linearisation;

use super::components::{Force, Torque};
use bevy_ecs::prelude::*;

/// Clears the force and torque accumulators at the start of a step.
pub fn clear_accumulators(mut q: Query<(&mut Force, &mut Torque)>) {
    for (mut f, mut t) in &mut q {
        f.0 = Default::default();
        t.0 = Default::default();
    }
}
