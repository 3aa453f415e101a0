//! Contacts: Rapier detects (broad and narrow phase, on the current positions), our
//! Hertz–Mindlin system computes the forces. A `PhysicsHooks` filter keeps Rapier's impulse solver
//! off every pair; Rapier's rigid-body integrator is never run.

mod bridge;
pub mod hertz_mindlin;
mod periodic;

pub use bridge::{RapierScene, detect_contacts, sync_colliders};
pub use hertz_mindlin::{ContactLog, ContactModel, ContactRecord, SpringHistory, hertz_mindlin_system};
pub use periodic::{Periodic, wrap_periodic};
