use crate::forces::rotational_drag::rotational_drag_coefficient;
use crate::systems::components::{FluidAtParticle, RotationalDrag, Sphere};
use crate::systems::resources::FluidProperties;
use bevy_ecs::prelude::*;

/// Rotational drag toward half the fluid vorticity; applied implicitly by the spin update.
pub fn rotational_drag_system(
    fluid: Res<FluidProperties>,
    mut q: Query<(&Sphere, &FluidAtParticle, &mut RotationalDrag)>,
) {
    for (sphere, sample, mut r) in &mut q {
        r.coefficient = rotational_drag_coefficient(sphere.diameter, fluid.density, fluid.kinematic_viscosity);
        r.target = sample.0.vorticity * 0.5;
    }
}
