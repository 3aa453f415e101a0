use super::model::{ForceModel, never, no_resources};
use crate::components::{FluidAtParticle, Moving, RotationalDrag, Sphere};
use crate::resources::FluidProperties;
use bevy_ecs::prelude::*;
use saltus_kernels::forces::rotational_drag::rotational_drag_coefficient;
use saltus_kernels::forces::rotational_drag::rotational_drag_torque;

/// Rotational drag toward half the fluid vorticity; applied implicitly by the spin update.
pub fn rotational_drag_system(
    fluid: Res<FluidProperties>,
    mut q: Query<(&Sphere, &FluidAtParticle, &mut RotationalDrag), Moving>,
) {
    for (sphere, sample, mut r) in &mut q {
        r.coefficient = rotational_drag_coefficient(sphere.diameter, fluid.density, fluid.kinematic_viscosity);
        r.target = sample.0.vorticity * 0.5;
    }
}

/// Viscous torque on the spin (a torque: `saltus check` reports it over the radius).
pub const MODEL: ForceModel = ForceModel {
    key: "rotational_drag",
    samples_fluid: true,
    reactive: false,
    every_step: false,
    on: |f| f.rotational_drag.is_some(),
    vanishes: never,
    system: |s, slot| {
        s.add_systems(rotational_drag_system.in_set(slot));
    },
    resources: no_resources,
    components: |e, _, _| {
        e.insert(RotationalDrag::default());
    },
    initial: |s| {
        let (d, fl) = (s.grain.diameter, &s.case.fluid);
        let w = saltus_kernels::math::vec3(s.grain.spin);
        rotational_drag_torque(d, fl.density, fl.nu(), s.sample.vorticity, w).norm() / (0.5 * d)
    },
};
