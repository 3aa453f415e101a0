use super::model::{ForceModel, no_components, no_resources, prescribed};
use crate::components::{FluidAtParticle, Force, Moving, Sphere};
use bevy_ecs::prelude::*;
use saltus_kernels::forces::pressure_gradient::pressure_gradient_force;

/// Pressure-gradient force (supplement eq. 5).
pub fn pressure_gradient_system(mut q: Query<(&Sphere, &FluidAtParticle, &mut Force), Moving>) {
    for (sphere, sample, mut f) in &mut q {
        f.bypass_change_detection().0 += pressure_gradient_force(sphere.diameter, sample.0.pressure_gradient);
    }
}

/// Pressure-gradient force of the undisturbed flow (its reaction is the flow's own pressure).
pub const MODEL: ForceModel = ForceModel {
    key: "pressure_gradient",
    samples_fluid: true,
    reactive: false,
    every_step: false,
    on: |f| f.pressure_gradient.is_some(),
    vanishes: |c| prescribed(c).is_some_and(|f| f.unforced()),
    system: |s, slot| {
        s.add_systems(pressure_gradient_system.in_set(slot));
    },
    resources: no_resources,
    components: no_components,
    initial: |s| pressure_gradient_force(s.grain.diameter, s.sample.pressure_gradient).norm(),
};
