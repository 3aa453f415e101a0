//! Fluid–particle force laws of the physics supplement, section 1.1. One law per file; each is a
//! pure function of the particle and the fluid sample at it.

pub mod added_mass;
pub mod basset;
pub mod buoyancy_gravity;
pub mod drag;
pub mod lift;
pub mod pressure_gradient;
pub mod rotational_drag;
pub mod viscous_stress;
