//! Contacts: Rapier detects (its broad phase, on the current positions, reporting candidate
//! pairs as they appear and go), our Hertz–Mindlin system computes the forces from the exact
//! sphere geometry. Rapier's narrow phase, solver and integrator are never run.

mod bridge;
pub mod hertz_mindlin;
mod pair_list;
mod periodic;

pub use bridge::{RapierScene, detect_contacts, sync_colliders};
pub use hertz_mindlin::{ContactLog, ContactModel, ContactRecord, hertz_mindlin_system};
pub use pair_list::{Candidate, PairKey, PairList};
pub use periodic::{Periodic, wrap_periodic};
