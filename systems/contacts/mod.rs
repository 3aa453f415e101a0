//! Contacts: a detector lists candidate pairs on the current positions, our Hertz–Mindlin
//! system computes the forces from the exact sphere geometry. The case chooses the detector:
//! saltus's own Verlet list on a cell grid (default), or Rapier's broad phase (its narrow phase,
//! solver and integrator are never run for grain pairs). Surfaces that are not planes go through
//! Rapier's narrow phase and contact hook (`surfaces.rs`).

mod bridge;
mod candidates;
mod cell_grid;
mod cell_list;
pub mod hertz_mindlin;
pub mod model;
mod pair_list;
mod periodic;
mod surfaces;

use bevy_ecs::prelude::*;
pub use bridge::{RapierScene, detect_contacts, sync_colliders};
pub use candidates::Candidates;
pub use cell_list::{CellList, refresh_cell_list};
pub use hertz_mindlin::{
    ContactLog, ContactModel, ContactRecord, ContactTally, DashpotRates, MIN_PAIRS_PER_THREAD, NewGrains,
    hertz_mindlin_system,
};
pub use pair_list::{Candidate, PairKey, PairList};
pub use periodic::Periodic;
pub use surfaces::{SurfaceModel, SurfaceScene, detect_surface_contacts};

/// The candidates of the world's detector, whichever the case chose (`None`: no contacts).
pub fn detector(world: &World) -> Option<&dyn Candidates> {
    if let Some(r) = world.get_resource::<RapierScene>() {
        return Some(r);
    }
    world.get_resource::<CellList>().map(|c| c as &dyn Candidates)
}
