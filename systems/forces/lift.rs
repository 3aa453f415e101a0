use super::add_force;
use super::model::{ForceModel, never, no_components};
use crate::components::{FluidAtParticle, FluidReaction, Force, Moving, Sphere, Spin, Velocity};
use crate::resources::{FluidProperties, LiftModel};
use crate::rows::{TABLES, threads_for_heavy};
use crate::workers::StepThreads;
use bevy_ecs::prelude::*;
use saltus_kernels::forces::lift::loth_dorgan_lift;

/// Loth & Dorgan shear + spin lift (supplement eqs. 8–15, directions per anchors section 4), the
/// grains shared among the step's threads.
#[allow(clippy::type_complexity)]
pub fn lift_system(
    fluid: Res<FluidProperties>,
    model: Res<LiftModel>,
    mut threads: StepThreads,
    mut q: Query<(&Sphere, &Velocity, &Spin, &FluidAtParticle, &mut Force, Option<&mut FluidReaction>), Moving>,
) {
    let (workers, threads) = threads.get();
    let (rho, nu, mode) = (fluid.density, fluid.kinematic_viscosity, model.0);
    for (sphere, u, spin, sample, mut f, mut reaction) in q.contiguous_iter_mut().expect(TABLES) {
        let n = sphere.len();
        let rows = (
            sphere,
            u,
            spin,
            sample,
            f.bypass_change_detection(),
            reaction.as_mut().map(|r| r.bypass_change_detection()),
        );
        workers.rows(rows, n, threads_for_heavy(n, threads), |(sphere, u, spin, sample, f, mut reaction), _| {
            for i in 0..sphere.len() {
                let s = &sample[i].0;
                let w = s.velocity - u[i].0;
                let force = loth_dorgan_lift(w, s.vorticity, spin[i].0, sphere[i].diameter, rho, nu, mode);
                add_force(&mut f[i], reaction.as_deref_mut().map(|r| &mut r[i]), force);
            }
        });
    }
}

/// Lift (Loth & Dorgan): its spin part sized as the case says; returns its reaction.
pub const MODEL: ForceModel = ForceModel {
    key: "lift",
    samples_fluid: true,
    reactive: true,
    every_step: false,
    on: |f| f.lift.is_some(),
    vanishes: never,
    system: |s, slot| {
        s.add_systems(lift_system.in_set(slot));
    },
    resources: |world, case| {
        world.insert_resource(LiftModel(case.forces.lift.as_ref().expect("lift is on").spin));
    },
    components: no_components,
    initial: |s| {
        let (spin, fl) = (s.case.forces.lift.as_ref().expect("lift is on").spin, &s.case.fluid);
        let w = saltus_kernels::math::vec3(s.grain.spin);
        loth_dorgan_lift(s.slip, s.sample.vorticity, w, s.grain.diameter, fl.density, fl.nu(), spin).norm()
    },
};
