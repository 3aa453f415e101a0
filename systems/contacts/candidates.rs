//! What the force system needs of a detector: its candidate pairs, each with its spring.

use super::bridge::RapierScene;
use super::cell_list::CellList;
use super::pair_list::{Candidate, PairKey};
use bevy_ecs::prelude::*;

/// A contact detector's candidate pairs.
pub trait Candidates {
    /// The candidates, in an order fixed by the run's history.
    fn candidates(&self) -> &[Candidate];
    /// The same, for the force system to advance their springs.
    fn candidates_mut(&mut self) -> &mut [Candidate];
    /// Whether `key` is a candidate.
    fn is_candidate(&self, key: PairKey) -> bool;
}

/// The candidates of the world's detector, whichever the case chose (`None`: no contacts).
pub fn detector(world: &World) -> Option<&dyn Candidates> {
    if let Some(r) = world.get_resource::<RapierScene>() {
        return Some(r);
    }
    world.get_resource::<CellList>().map(|c| c as &dyn Candidates)
}
