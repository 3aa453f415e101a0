//! saltus — an LES–DEM simulator of sediment transport.
//!
//! Layers, with dependencies pointing one way (kernels <- systems <- application):
//! - the kernels, a crate of their own (`saltus-kernels`, root `src/kernels.rs`): force laws,
//!   the contact law, integrators, fluid fields, the LES solver. Plain functions on plain
//!   numbers and vectors, no scheduling, no case schema; re-exported here under their names.
//! - `src/` besides them (this crate root): the case schema, beds, saltation statistics and
//!   reports, export.
//! - [`systems`] (the `systems/` folder): the bevy_ecs layer — components, resources, one
//!   system per job, the schedule built from a case, the MCAP recorder, the run loop.
//! - `src/plot.rs`: every figure (charts as SVG, rendered to PNG).
//! - `src/main.rs`, `src/cli/`: the `saltus` command line.
//!
//! All quantities are f64 in SI units.

pub use saltus_kernels::{
    contact, derived, fluid, forces, integrate, les, math, persist, persist_fields, rng, special, surface, validation,
};

pub mod bed;
pub mod case;
pub mod decompose;
pub mod export;
pub mod plot;
pub mod saltation;

#[path = "../systems/mod.rs"]
pub mod systems;
