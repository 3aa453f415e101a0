use super::registry::{ForceModel, no_components};
use crate::forces::lift::loth_dorgan_lift;
use crate::systems::components::{Fixed, FluidAtParticle, FluidReaction, Force, Sphere, Spin, Velocity};
use crate::systems::resources::{FluidProperties, LiftModel};
use bevy_ecs::prelude::*;

/// Loth & Dorgan shear + spin lift (supplement eqs. 8–15, directions per anchors section 4).
pub fn lift_system(
    fluid: Res<FluidProperties>,
    model: Res<LiftModel>,
    mut q: Query<(&Sphere, &Velocity, &Spin, &FluidAtParticle, &mut Force, Option<&mut FluidReaction>), Without<Fixed>>,
) {
    for (sphere, u, spin, sample, mut f, reaction) in &mut q {
        let w = sample.0.velocity - u.0;
        let force = loth_dorgan_lift(
            w,
            sample.0.vorticity,
            spin.0,
            sphere.diameter,
            fluid.density,
            fluid.kinematic_viscosity,
            model.0,
        );
        f.bypass_change_detection().0 += force;
        if let Some(mut r) = reaction {
            r.reactive += force;
        }
    }
}

/// Lift (Loth & Dorgan): its spin part sized as the case says; returns its reaction.
pub const MODEL: ForceModel = ForceModel {
    key: "lift",
    samples_fluid: true,
    reactive: true,
    on: |f| f.lift.is_some(),
    system: |s, slot| {
        s.add_systems(lift_system.in_set(slot));
    },
    resources: |world, case| {
        world.insert_resource(LiftModel(case.forces.lift.as_ref().expect("lift is on").spin));
    },
    components: no_components,
    initial: |s| {
        let (spin, fl) = (s.case.forces.lift.as_ref().expect("lift is on").spin, &s.case.fluid);
        let w = crate::math::vec3(s.grain.spin);
        loth_dorgan_lift(s.slip, s.sample.vorticity, w, s.grain.diameter, fl.density, fl.nu(), spin).norm()
    },
};
