use super::add_force;
use super::model::{ForceModel, no_resources, prescribed};
use crate::components::{AddedMass, FluidAtParticle, FluidReaction, Force, Moving, Sphere};
use crate::resources::FluidProperties;
use crate::rows::{TABLES, threads_for};
use crate::workers::StepThreads;
use bevy_ecs::prelude::*;
use saltus_kernels::forces::added_mass::added_mass;
use saltus_kernels::forces::added_mass::added_mass_fluid_force;

/// The fluid-acceleration part of added mass (supplement eq. 16); the particle-acceleration part
/// is the [`AddedMass`] inertia the integrator adds to the particle's mass. The grains are
/// shared among the step's threads.
pub fn added_mass_system(
    fluid: Res<FluidProperties>,
    mut threads: StepThreads,
    mut q: Query<(&Sphere, &AddedMass, &FluidAtParticle, &mut Force, Option<&mut FluidReaction>), Moving>,
) {
    let (workers, threads) = threads.get();
    let rho = fluid.density;
    for (sphere, am, sample, mut f, mut reaction) in q.contiguous_iter_mut().expect(TABLES) {
        let n = sphere.len();
        let rows =
            (sphere, am, sample, f.bypass_change_detection(), reaction.as_mut().map(|r| r.bypass_change_detection()));
        workers.rows(rows, n, threads_for(n, threads), |(sphere, am, sample, f, mut reaction), _| {
            for i in 0..sphere.len() {
                let force =
                    added_mass_fluid_force(am[i].coefficient, rho, sphere[i].diameter, sample[i].0.material_derivative);
                add_force(&mut f[i], reaction.as_deref_mut().map(|r| &mut r[i]), force);
            }
        });
    }
}

/// Added mass: inertia on the left-hand side and the fluid's acceleration force; returns its
/// reaction.
pub const MODEL: ForceModel = ForceModel {
    key: "added_mass",
    samples_fluid: true,
    reactive: true,
    every_step: false,
    on: |f| f.added_mass.is_some(),
    vanishes: |c| prescribed(c).is_some_and(|f| f.never_accelerates()),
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
