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
        f.0 += force;
        if let Some(mut r) = reaction {
            r.reactive += force;
        }
    }
}
