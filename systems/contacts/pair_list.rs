//! Candidate contact pairs, kept from Rapier's broad-phase pair events, with each pair's
//! tangential spring stored beside it.
//!
//! A candidate is a pair of grains, or a grain and a wall, whose boxes overlap in Rapier's broad
//! phase. Rapier reports a pair once when it appears and once when it goes, so the list changes
//! only at those events and the force loop walks a flat array. Grain pairs are keyed by the two
//! grain ids, not by colliders: a pair that touches across a periodic face is found twice (each
//! grain with the other's image), and again as a pair of real grains once one of them wraps; all
//! of these are one candidate, so its spring survives the wrap. The force loop takes the nearest
//! periodic copy of the partner.

use saltus_kernels::math::Vec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// What a candidate pair is: grains `i < j`, or a grain against a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PairKey {
    Grains(u32, u32),
    Wall { grain: u32, wall: u32 },
}

impl PairKey {
    /// The key of grains `a` and `b`, in either order.
    pub fn grains(a: u32, b: u32) -> PairKey {
        PairKey::Grains(a.min(b), a.max(b))
    }

    /// The key as one number: the list's sort order (grain pairs by i then j, then walls).
    pub fn packed(self) -> u64 {
        match self {
            PairKey::Grains(i, j) => (i as u64) << 32 | j as u64,
            PairKey::Wall { grain, wall } => 1 << 63 | (wall as u64) << 32 | grain as u64,
        }
    }
}

/// One candidate pair and its contact history, in one cache line (the force loop reads every
/// candidate at every step; one straddling two lines costs two).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(64))]
pub struct Candidate {
    pub key: PairKey,
    /// Accumulated tangential displacement [m]; zero while the pair is apart.
    pub spring: Vec3,
    /// Damping ratio beta of this contact, fixed at its first touch by the wet restitution
    /// model (`contacts.restitution_model = "stokes"`); NaN while the pair is apart or when
    /// the law's own damping applies.
    pub damping: f64,
    /// The pair's effective radius R* [m] and mass m* [kg], worked out at its first touch and
    /// kept, since they depend on the two grains only; NaN before. Not in snapshots: a resumed
    /// run works out the same values again.
    pub pair: [f64; 2],
    /// How many of Rapier's collider pairs stand for this candidate (one or more: a grain and
    /// an image, the other way round, the two real grains; see the module doc).
    refs: u8,
    /// Whether the pair touched at the last step, so that its spring or wet damping may hold
    /// a history to forget when it parts: the force loop writes nothing to an apart pair
    /// without one. Not in snapshots: it follows from the spring and the damping.
    pub(super) held: bool,
}

impl Candidate {
    /// Forgets the contact's history: the pair is apart.
    #[inline]
    pub(super) fn part(&mut self) {
        self.spring = Vec3::zeros();
        self.damping = f64::NAN;
        self.held = false;
    }

    /// A pair with the history `spring` [m] and `damping` [-] (NaN: none) another MPI rank
    /// held for it.
    pub fn with_history(key: PairKey, spring: Vec3, damping: f64) -> Self {
        Candidate { spring, damping, held: spring != Vec3::zeros() || !damping.is_nan(), ..Candidate::new(key) }
    }

    /// A pair with no spring yet.
    pub(super) fn new(key: PairKey) -> Self {
        Candidate { key, spring: Vec3::zeros(), damping: f64::NAN, pair: [f64::NAN; 2], refs: 1, held: false }
    }
}

/// Multiply-shift hasher for the packed keys: fast, and the same on every run.
#[derive(Default)]
pub struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ *b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, k: u64) {
        self.0 = (k ^ (k >> 29)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    }
}

/// The candidate pairs of the scene.
#[derive(Default, Debug)]
pub struct PairList {
    pairs: Vec<Candidate>,
    /// Slot in `pairs` of each packed key.
    slots: HashMap<u64, u32, BuildHasherDefault<PairHasher>>,
    /// Candidates added or moved since the list was last sorted.
    shuffled: usize,
}

impl PairList {
    /// A collider pair standing for `key` appeared.
    pub fn add(&mut self, key: PairKey) {
        let n = self.pairs.len() as u32;
        let slot = *self.slots.entry(key.packed()).or_insert(n);
        if slot == n {
            self.pairs.push(Candidate::new(key));
            self.shuffled += 1;
        } else {
            self.pairs[slot as usize].refs += 1;
        }
    }

    /// A collider pair standing for `key` went; the candidate goes with its last one. Unknown
    /// keys are ignored (Rapier deletes pairs we never took).
    pub fn remove(&mut self, key: PairKey) {
        let Some(&slot) = self.slots.get(&key.packed()) else { return };
        let c = &mut self.pairs[slot as usize];
        c.refs -= 1;
        if c.refs > 0 {
            return;
        }
        self.slots.remove(&key.packed());
        self.pairs.swap_remove(slot as usize);
        if let Some(moved) = self.pairs.get(slot as usize) {
            self.slots.insert(moved.key.packed(), slot);
            self.shuffled += 1;
        }
    }

    /// Sorts the candidates by grain once enough of them arrived out of order, so the force
    /// loop walks the grains' data in memory order: in a bed the list is otherwise in the order
    /// the pairs first met, and the loop spends its time waiting on memory. Sorting only after
    /// a quarter of the list changed keeps its cost a small share of the steps between.
    pub fn tidy(&mut self) {
        if self.shuffled * 4 < self.pairs.len() {
            return;
        }
        self.pairs.sort_unstable_by_key(|c| c.key.packed());
        for (slot, c) in self.pairs.iter().enumerate() {
            *self.slots.get_mut(&c.key.packed()).expect("every candidate has a slot") = slot as u32;
        }
        self.shuffled = 0;
    }

    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Candidates, in a fixed order for a given history of events.
    pub fn iter(&self) -> impl Iterator<Item = &Candidate> {
        self.pairs.iter()
    }

    pub fn as_slice(&self) -> &[Candidate] {
        &self.pairs
    }

    /// The candidates as a slice, to share between threads.
    pub fn as_mut_slice(&mut self) -> &mut [Candidate] {
        &mut self.pairs
    }

    /// Whether `key` is a candidate.
    pub fn contains(&self, key: PairKey) -> bool {
        self.slots.contains_key(&key.packed())
    }

    /// Springs held: candidates whose spring is not zero (only touching pairs hold one).
    pub fn springs_held(&self) -> usize {
        self.pairs.iter().filter(|c| c.spring != Vec3::zeros()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removal_keeps_every_remaining_key_findable() {
        let mut list = PairList::default();
        for j in 1..6 {
            list.add(PairKey::grains(0, j));
        }
        list.add(PairKey::Wall { grain: 3, wall: 0 });
        list.remove(PairKey::grains(2, 0));
        list.remove(PairKey::grains(0, 1));
        assert_eq!(list.len(), 4);
        for c in list.iter() {
            assert!(list.contains(c.key));
        }
        assert!(!list.contains(PairKey::grains(0, 2)));
        for (slot, c) in list.pairs.iter().enumerate() {
            assert_eq!(list.slots[&c.key.packed()] as usize, slot);
        }
    }

    #[test]
    fn tidying_sorts_by_grain_and_keeps_springs_with_their_pairs() {
        let mut list = PairList::default();
        for (a, b) in [(5, 9), (0, 3), (2, 7), (0, 1)] {
            list.add(PairKey::grains(a, b));
        }
        list.add(PairKey::Wall { grain: 1, wall: 0 });
        for c in list.as_mut_slice() {
            if let PairKey::Grains(i, j) = c.key {
                c.spring = Vec3::new(i as f64, j as f64, 0.0);
            }
        }
        list.tidy();
        let keys: Vec<_> = list.iter().map(|c| c.key).collect();
        assert_eq!(
            keys,
            [
                PairKey::Grains(0, 1),
                PairKey::Grains(0, 3),
                PairKey::Grains(2, 7),
                PairKey::Grains(5, 9),
                PairKey::Wall { grain: 1, wall: 0 }
            ]
        );
        for c in list.iter() {
            if let PairKey::Grains(i, j) = c.key {
                assert_eq!(c.spring, Vec3::new(i as f64, j as f64, 0.0));
            }
            assert_eq!(list.pairs[list.slots[&c.key.packed()] as usize].key, c.key);
        }
    }

    #[test]
    fn a_pair_seen_through_two_collider_pairs_goes_with_the_second_removal() {
        let mut list = PairList::default();
        list.add(PairKey::grains(4, 7));
        list.add(PairKey::grains(7, 4));
        list.remove(PairKey::grains(4, 7));
        assert!(list.contains(PairKey::grains(4, 7)));
        list.remove(PairKey::grains(4, 7));
        assert!(list.is_empty());
        // A deletion Rapier reports for a pair never taken changes nothing.
        list.remove(PairKey::grains(1, 2));
        assert!(list.is_empty());
    }

    #[test]
    fn wall_and_grain_keys_do_not_collide() {
        assert_ne!(PairKey::grains(0, 1).packed(), PairKey::Wall { grain: 1, wall: 0 }.packed());
        assert_eq!(PairKey::grains(3, 9), PairKey::grains(9, 3));
    }
}

impl Default for Candidate {
    fn default() -> Self {
        Candidate::new(PairKey::Grains(0, 0))
    }
}

impl saltus_kernels::persist::Persist for PairKey {
    fn put(&self, w: &mut saltus_kernels::persist::Writer) {
        w.u64(self.packed());
    }
    fn get(&mut self, r: &mut saltus_kernels::persist::Reader) -> Result<(), String> {
        let k = r.u64()?;
        *self = if k >> 63 == 1 {
            PairKey::Wall { grain: k as u32, wall: ((k >> 32) as u32) & 0x7fff_ffff }
        } else {
            PairKey::Grains((k >> 32) as u32, k as u32)
        };
        Ok(())
    }
}

impl saltus_kernels::persist::Persist for Candidate {
    fn put(&self, w: &mut saltus_kernels::persist::Writer) {
        saltus_kernels::persist::Persist::put(&self.key, w);
        saltus_kernels::persist::Persist::put(&self.spring, w);
        saltus_kernels::persist::Persist::put(&self.damping, w);
        saltus_kernels::persist::Persist::put(&self.refs, w);
    }
    fn get(&mut self, r: &mut saltus_kernels::persist::Reader) -> Result<(), String> {
        saltus_kernels::persist::Persist::get(&mut self.key, r)?;
        saltus_kernels::persist::Persist::get(&mut self.spring, r)?;
        saltus_kernels::persist::Persist::get(&mut self.damping, r)?;
        saltus_kernels::persist::Persist::get(&mut self.refs, r)?;
        self.held = self.spring != Vec3::zeros() || !self.damping.is_nan();
        Ok(())
    }
}
