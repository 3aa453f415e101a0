use super::registry::{ForceModel, no_resources};
use crate::forces::added_mass::added_mass;
use crate::forces::added_mass::added_mass_fluid_force;
use crate::systems::components::{AddedMass, FluidAtParticle, FluidReaction, Force, Sphere};
use crate::systems::resources::FluidProperties;
use bevy_ecs::prelude::*;

/// The fluid-acceleration part of added mass (supplement eq. 16); the particle-acceleration part
/// is the [`AddedMass`] inertia the integrator adds to the particle's mass.
pub fn added_mass_system(
    fluid: Res<FluidProperties>,
    mut q: Query<(&Sphere, &AddedMass, &FluidAtParticle, &mut Force, Option<&mut FluidReaction>)>,
) {
    for (sphere, am, sample, mut f, reaction) in &mut q {
        let force =
            added_mass_fluid_force(am.coefficient, fluid.density, sphere.diameter, sample.0.material_derivative);
        f.bypass_change_detection().0 += force;
        if let Some(mut r) = reaction {
            r.reactive += force;
        }
    }
}

/// Added mass: inertia on the left-hand side and the fluid's acceleration force; returns its
/// reaction.
pub const MODEL: ForceModel = ForceModel {
    key: "added_mass",
    samples_fluid: true,
    reactive: true,
    on: |f| f.added_mass.is_some(),
    system: |s, slot| {
        s.add_systems(added_mass_system.in_set(slot));
    },
    resources: no_resources,
    components: |e, case, g| {
        let c = case.forces.added_mass.as_ref().expect("added mass is on").coefficient;
        e.insert(AddedMass { coefficient: c, mass: added_mass(c, case.fluid.density, g.diameter) });
    },
    initial: |s| {
        let c = s.case.forces.added_mass.as_ref().expect("added mass is on").coefficient;
        added_mass_fluid_force(c, s.case.fluid.density, s.grain.diameter, s.sample.material_derivative).norm()
    },
};
