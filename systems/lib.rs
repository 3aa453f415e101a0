//! The ECS layer: particles are bevy_ecs entities, each force law is one small system, and the
//! schedule built from a case holds only the systems that case switched on (the
//! `saltus-systems` crate, on top of `saltus-kernels` and `saltus-scene`).

pub mod checkpoint;
pub mod components;
pub mod contacts;
pub mod footprint;
pub mod forces;
pub mod integrate;
pub mod les_build;
pub mod les_flow;
#[cfg(feature = "mpi")]
pub mod ranks;
pub mod recorder;
pub mod resources;
pub mod rows;
pub mod run;
pub mod sample_fluid;
pub mod schedule;
pub mod share;
pub mod spawn;
pub mod stability;
pub mod stage_times;
pub mod statistics;
pub mod step_set;
pub mod workers;
