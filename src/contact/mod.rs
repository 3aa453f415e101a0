//! Hertz–Mindlin contact law of the supplement, section 1.2 (eqs. 22–30), after Zhu, Zhou, Yang &
//! Yu (2007), built from slots the way LAMMPS `pair granular` composes a law: normal (Hertz),
//! damping (viscoelastic, from the restitution coefficient), tangential (Mindlin spring with
//! history and Coulomb limit), rolling (optional). The slots are checked together once
//! ([`ContactLaw::validate`]); the force of one contact is a pure function
//! ([`ContactLaw::pair_force`]).

pub mod geometry;
pub mod ghosts;
pub mod lanes;
mod law;
mod material;
pub mod migration;
mod stable_damping;
mod timestep;
mod wet;

pub use law::*;
pub use material::*;
pub use stable_damping::*;
pub use timestep::*;
pub use wet::*;
