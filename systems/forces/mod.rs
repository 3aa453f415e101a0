//! One system per fluid force, each adding into the [`Force`](super::components::Force)
//! accumulator (or, for drag, preparing the implicit coefficient).

mod added_mass;
mod basset;
mod buoyancy_gravity;
mod drag;
pub mod held;
mod lift;
mod model;
mod pressure_gradient;
pub mod registry;
mod rotational_drag;
mod viscous_stress;

pub use added_mass::added_mass_system;
pub use basset::basset_system;
pub use buoyancy_gravity::buoyancy_gravity_system;
pub use drag::bed_drag_system;
pub use lift::lift_system;
pub use pressure_gradient::pressure_gradient_system;
pub use rotational_drag::rotational_drag_system;
pub use viscous_stress::viscous_stress_system;

use super::components::{FluidReaction, Force, Moving, Torque};
use bevy_ecs::prelude::*;
use saltus_kernels::math::Vec3;

/// Adds a fluid force [N] to a grain's accumulator and, where the grain returns its reaction to
/// a two-way coupled flow, to its reactive sum.
#[inline(always)]
fn add_force(f: &mut Force, reaction: Option<&mut FluidReaction>, force: Vec3) {
    f.0 += force;
    if let Some(r) = reaction {
        r.reactive += force;
    }
}

/// Clears the force and torque accumulators of the moving grains at the start of a step, in a
/// scene with no contact law (a fixed grain's are never read).
pub fn clear_accumulators(mut q: Query<(&mut Force, &mut Torque, Option<&mut FluidReaction>), Moving>) {
    // No system reads change ticks: writing them would only cost a store per component.
    for (mut f, mut t, r) in &mut q {
        f.bypass_change_detection().0 = Default::default();
        t.bypass_change_detection().0 = Default::default();
        if let Some(mut r) = r {
            r.reactive = Default::default();
        }
    }
}

/// Clears the moving grains' reactive force sums at the start of a step, where the contact law
/// sets the force and torque accumulators (see [`clear_accumulators`]).
pub fn clear_reactions(mut q: Query<&mut FluidReaction, Moving>) {
    for mut r in &mut q {
        r.reactive = Default::default();
    }
}
