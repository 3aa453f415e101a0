use super::components::{FluidAtParticle, Position};
use super::resources::{Clock, Fluid};
use bevy_ecs::prelude::*;

/// Samples the fluid field at every particle that carries a [`FluidAtParticle`].
pub fn sample_fluid(clock: Res<Clock>, fluid: Res<Fluid>, mut q: Query<(&Position, &mut FluidAtParticle)>) {
    for (x, mut sample) in &mut q {
        sample.0 = fluid.0.sample(x.0, clock.time);
    }
}
