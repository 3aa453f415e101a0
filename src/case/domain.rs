//! The `[domain]` table: the periodic directions of the box; its keys and reference rows (its
//! bounds are checked against the grains by the contacts, the LES and the surfaces).

use super::key::Key;
use serde::Deserialize;

/// The reference rows of `[domain]`.
#[rustfmt::skip]
pub(super) const KEYS: &[Key] = &[
    Key { name: "`domain.periodic_x`, `domain.periodic_y`", unit: "m", default: "none", allowed: "bounds more than 2 D apart", meaning: "periodic directions" },
];

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Periodic in x between these bounds [m].
    pub periodic_x: Option<[f64; 2]>,
    /// Periodic in y between these bounds [m].
    pub periodic_y: Option<[f64; 2]>,
}
