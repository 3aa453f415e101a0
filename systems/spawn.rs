//! Builds the world of a case: resources, then one entity per grain carrying only the
//! components that the case's forces need.

use super::components::*;
use super::resources::*;
use crate::case::{Case, FluidKind, GrainSpec};
use crate::fluid::FluidField;
use crate::forces::added_mass::added_mass;
use crate::math::{sphere_volume, vec3};
use crate::rng::SplitMix64;
use bevy_ecs::prelude::*;

/// Every grain of the case, listed ones first, then generated ones in draw order.
pub fn grains(case: &Case) -> Vec<GrainSpec> {
    let mut out = case.particles.grains.clone();
    if let Some(g) = &case.particles.generator {
        let mut rng = SplitMix64::new(g.seed);
        for _ in 0..g.count {
            let position = [0, 1, 2].map(|k| rng.uniform(g.region_min[k], g.region_max[k]));
            out.push(GrainSpec {
                diameter: g.diameter,
                density: g.density,
                position,
                velocity: g.velocity,
                spin: [0.0; 3],
            });
        }
    }
    out
}

/// Inserts the resources and spawns the particles of `case` into `world`.
pub fn populate(world: &mut World, case: &Case) {
    let rho_f = case.fluid.density;
    world.insert_resource(Clock::new(case.time.step));
    world.insert_resource(Gravity(vec3(case.gravity)));
    world.insert_resource(FluidProperties { density: rho_f, kinematic_viscosity: case.fluid.nu() });
    world.insert_resource(IntegratorSettings { alpha: case.integrator.crank_nicolson_alpha });
    world.insert_resource(Fault::default());
    let field = match case.fluid.kind {
        FluidKind::Quiescent => FluidField::Quiescent,
        FluidKind::Uniform => FluidField::Uniform { velocity: vec3(case.fluid.velocity.unwrap_or_default()) },
    };
    world.insert_resource(Fluid(field));

    let forces = &case.forces;
    let needs_fluid = forces.drag.is_some() || forces.added_mass.is_some();
    for (i, g) in grains(case).iter().enumerate() {
        let sphere = Sphere { diameter: g.diameter, density: g.density, mass: g.density * sphere_volume(g.diameter) };
        let mut e = world.spawn((
            ParticleId(i as u32),
            sphere,
            Position(vec3(g.position)),
            Velocity(vec3(g.velocity)),
            Spin(vec3(g.spin)),
            Force::default(),
            Torque::default(),
        ));
        if needs_fluid {
            e.insert(FluidAtParticle::default());
        }
        if let Some(drag) = &forces.drag {
            e.insert(Drag { law: drag.law, beta: 0.0 });
        }
        if let Some(am) = &forces.added_mass {
            e.insert(AddedMass { coefficient: am.coefficient, mass: added_mass(am.coefficient, rho_f, g.diameter) });
        }
    }
}
