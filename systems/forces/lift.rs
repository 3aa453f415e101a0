use crate::forces::lift::loth_dorgan_lift;
use crate::systems::components::{FluidAtParticle, Force, Sphere, Spin, Velocity};
use crate::systems::resources::{FluidProperties, LiftModel};
use bevy_ecs::prelude::*;

/// Loth & Dorgan shear + spin lift (supplement eqs. 8–15, directions per anchors section 4).
pub fn lift_system(
    fluid: Res<FluidProperties>,
    model: Res<LiftModel>,
    mut q: Query<(&Sphere, &Velocity, &Spin, &FluidAtParticle, &mut Force)>,
) {
    for (sphere, u, spin, sample, mut f) in &mut q {
        let w = sample.0.velocity - u.0;
        f.0 += loth_dorgan_lift(
            w,
            sample.0.vorticity,
            spin.0,
            sphere.diameter,
            fluid.density,
            fluid.kinematic_viscosity,
            model.0,
        );
    }
}
