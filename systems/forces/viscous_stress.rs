use super::model::{ForceModel, no_components, no_resources, prescribed};
use crate::components::{FluidAtParticle, Force, Moving, Sphere};
use bevy_ecs::prelude::*;
use saltus_kernels::forces::viscous_stress::viscous_stress_force;

/// Force of the fluid's deviatoric stress (supplement eq. 6, sign per Maxey & Riley).
pub fn viscous_stress_system(mut q: Query<(&Sphere, &FluidAtParticle, &mut Force), Moving>) {
    for (sphere, sample, mut f) in &mut q {
        f.bypass_change_detection().0 += viscous_stress_force(sphere.diameter, sample.0.stress_divergence);
    }
}

/// Viscous-stress force of the undisturbed flow (its reaction is the flow's own stress).
pub const MODEL: ForceModel = ForceModel {
    key: "viscous_stress",
    samples_fluid: true,
    reactive: false,
    every_step: false,
    on: |f| f.viscous_stress.is_some(),
    vanishes: |c| prescribed(c).is_some_and(|f| f.unforced()),
    system: |s, slot| {
        s.add_systems(viscous_stress_system.in_set(slot));
    },
    resources: no_resources,
    components: no_components,
    initial: |s| viscous_stress_force(s.grain.diameter, s.sample.stress_divergence).norm(),
};
