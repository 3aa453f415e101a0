//! Saltation observables, as flume experiments measure them: hops detected from a grain's bed
//! contacts and height, the bedload transport rate, the threshold of motion and the flume
//! relations they are compared with. Pure functions and small state machines over a grain's
//! samples; the ECS system that feeds them lives in `systems/statistics.rs`.

pub mod flume;
pub mod hops;
pub mod moments;
pub mod moving;
pub mod near_bed;
pub mod report;
pub mod summary;
pub mod transport;
