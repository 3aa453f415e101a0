//! Fluid–particle force laws of the physics supplement, section 1.1. One law per file; each is a
//! pure function of the particle and the fluid sample at it.

pub mod added_mass;
pub mod buoyancy_gravity;
pub mod drag;
