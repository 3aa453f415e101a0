//! saltus — an LES–DEM simulator of sediment transport.
//!
//! Layers, with dependencies pointing one way (kernels <- systems <- application):
//! - `src/` (this crate root): pure physics and data — force laws, integrators, fluid fields,
//!   the case schema. Plain functions on plain numbers and vectors, no scheduling.
//! - [`systems`] (the `systems/` folder): the bevy_ecs layer — components, resources, one
//!   system per job, the schedule built from a case, the MCAP recorder, the run loop.
//! - `src/main.rs`: the `saltus` command line.
//!
//! All quantities are f64 in SI units.

pub mod bed;
pub mod case;
pub mod contact;
pub mod derived;
pub mod export;
pub mod fluid;
pub mod forces;
pub mod integrate;
pub mod les;
pub mod math;
pub mod persist;
pub mod rng;
pub mod saltation;
pub mod special;
pub mod surface;
pub mod validation;

#[path = "../systems/mod.rs"]
pub mod systems;
