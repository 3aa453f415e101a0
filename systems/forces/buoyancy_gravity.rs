use super::model::{ForceModel, never, no_components, no_resources};
use crate::components::{Force, Moving, Sphere};
use crate::resources::{FluidProperties, Gravity};
use crate::rows::{TABLES, threads_for};
use crate::workers::StepThreads;
use bevy_ecs::prelude::*;
use saltus_kernels::forces::buoyancy_gravity::buoyancy_gravity;

/// Gravity and buoyancy (supplement eq. 7), the grains shared among the step's threads.
pub fn buoyancy_gravity_system(
    g: Res<Gravity>,
    fluid: Res<FluidProperties>,
    mut threads: StepThreads,
    mut q: Query<(&Sphere, &mut Force), Moving>,
) {
    let (workers, threads) = threads.get();
    for (sphere, mut f) in q.contiguous_iter_mut().expect(TABLES) {
        let n = sphere.len();
        workers.rows((sphere, f.bypass_change_detection()), n, threads_for(n, threads), |(sphere, f), _| {
            for (s, f) in sphere.iter().zip(f) {
                f.0 += buoyancy_gravity(s.diameter, s.density, fluid.density, g.0);
            }
        });
    }
}

/// Net weight: gravity and the hydrostatic buoyancy, which need no sample of the flow.
pub const MODEL: ForceModel = ForceModel {
    key: "buoyancy_gravity",
    samples_fluid: false,
    reactive: false,
    every_step: false,
    on: |f| f.buoyancy_gravity.is_some(),
    vanishes: never,
    system: |s, slot| {
        s.add_systems(buoyancy_gravity_system.in_set(slot));
    },
    resources: no_resources,
    components: no_components,
    initial: |s| {
        let g = saltus_kernels::math::vec3(s.case.gravity);
        buoyancy_gravity(s.grain.diameter, s.grain.density, s.case.fluid.density, g).norm()
    },
};
