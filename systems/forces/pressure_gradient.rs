use crate::forces::pressure_gradient::pressure_gradient_force;
use crate::systems::components::{FluidAtParticle, Force, Sphere};
use bevy_ecs::prelude::*;

/// Pressure-gradient force (supplement eq. 5).
pub fn pressure_gradient_system(mut q: Query<(&Sphere, &FluidAtParticle, &mut Force)>) {
    for (sphere, sample, mut f) in &mut q {
        f.0 += pressure_gradient_force(sphere.diameter, sample.0.pressure_gradient);
    }
}
