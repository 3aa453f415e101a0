//! What the force system needs of a detector: its candidate pairs, each with its spring.

use super::pair_list::{Candidate, PairKey};

/// A contact detector's candidate pairs.
pub trait Candidates {
    /// The candidates, in an order fixed by the run's history.
    fn candidates(&self) -> &[Candidate];
    /// The same, for the force system to advance their springs.
    fn candidates_mut(&mut self) -> &mut [Candidate];
    /// Whether `key` is a candidate.
    fn is_candidate(&self, key: PairKey) -> bool;
    /// How many grain ids (`0..n`) the detector indexes: every grain of the scene, on an MPI
    /// rank too, where the force system reads only the grains held there.
    fn grain_count(&self) -> usize;
    /// Whether the candidates are always in key order ([`PairKey::packed`]), so that the force
    /// loop can sum each grain's contacts in an order fixed by the keys alone.
    fn in_key_order(&self) -> bool {
        false
    }
}
