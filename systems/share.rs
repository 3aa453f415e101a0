//! What one MPI rank holds of the scene's grains: every rank builds the whole scene from the
//! case (the same grains, the same ids), then owns the grains whose centres lie in its brick,
//! holds as ghosts the others' grains near it, and passes the rest by: rank 0, which gathers
//! the scene, keeps their entities marked away, the other ranks despawn them. Markers on the
//! entities ([`Ghost`], [`Away`]) keep the integrators and forces to the owned grains; the
//! contact list pairs an owned grain with any grain held here, and never two grains of another
//! rank (`contacts/cell_list.rs`). The exchange that keeps the ghosts current, moves grains
//! between ranks and spawns and despawns them is `ranks/` (feature `mpi`).

use crate::components::{Away, Ghost, ParticleId};
use bevy_ecs::prelude::*;

/// What this rank holds of a grain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// This rank's own: it moves the grain and sums all its contacts.
    Owned,
    /// Another rank's, near this rank's brick: a partner in this rank's grains' contacts.
    Ghost,
    /// Neither: its record here is stale.
    Away,
}

impl Role {
    /// Whether a contact between grains of roles `self` and `other` is worked out here: one of
    /// the two is this rank's own, and neither is away.
    pub fn pairs_with(self, other: Role) -> bool {
        matches!((self, other), (Role::Owned, Role::Owned | Role::Ghost) | (Role::Ghost, Role::Owned))
    }
}

/// Sets each grain's markers to its role in `roles` (by particle id), changing only those whose
/// role changed.
pub fn mark(world: &mut World, roles: &[Role]) {
    let mut q = world.query::<(Entity, &ParticleId, Has<Ghost>, Has<Away>)>();
    let changed: Vec<(Entity, Role)> = q
        .iter(world)
        .filter_map(|(e, id, ghost, away)| {
            let now = if ghost {
                Role::Ghost
            } else if away {
                Role::Away
            } else {
                Role::Owned
            };
            let want = roles[id.0 as usize];
            (want != now).then_some((e, want))
        })
        .collect();
    set_roles(world, changed);
}

/// Sets the markers of each grain of `changed` (its entity and new role).
pub fn set_roles(world: &mut World, changed: impl IntoIterator<Item = (Entity, Role)>) {
    for (e, role) in changed {
        let mut grain = world.entity_mut(e);
        grain.remove::<(Ghost, Away)>();
        match role {
            Role::Ghost => grain.insert(Ghost),
            Role::Away => grain.insert(Away),
            Role::Owned => &mut grain,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contact_is_worked_out_where_one_of_its_grains_is_owned_and_neither_is_away() {
        use Role::*;
        let table = [
            (Owned, Owned, true),
            (Owned, Ghost, true),
            (Ghost, Owned, true),
            (Ghost, Ghost, false),
            (Owned, Away, false),
            (Away, Ghost, false),
            (Away, Away, false),
        ];
        for (a, b, want) in table {
            assert_eq!(a.pairs_with(b), want, "{a:?} with {b:?}");
        }
    }
}
