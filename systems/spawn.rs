//! Builds the world of a case: resources, then one entity per grain carrying only the
//! components that the case's forces need.

use super::components::*;
use super::resources::*;
use crate::case::{Case, FluidKind, FluidSpec, GrainSpec};
use crate::fluid::{FluidField, LogLaw, UniformHistory};
use crate::forces::added_mass::added_mass;
use crate::forces::basset::{BassetKernel, basset_prefactor};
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

/// The prescribed field a fluid table describes.
pub fn fluid_field(f: &FluidSpec) -> FluidField {
    let v = |a: Option<[f64; 3]>| vec3(a.unwrap_or_default());
    match f.kind {
        FluidKind::Quiescent => FluidField::Quiescent,
        FluidKind::Uniform => FluidField::Uniform(UniformHistory {
            velocity: v(f.velocity),
            acceleration: v(f.acceleration),
            oscillation_amplitude: v(f.oscillation_amplitude),
            oscillation_frequency: f.oscillation_frequency.unwrap_or(0.0),
            density: f.density,
        }),
        FluidKind::LinearShear => FluidField::LinearShear {
            base_velocity: v(f.velocity),
            shear_rate: f.shear_rate.unwrap_or(0.0),
            reference_height: f.reference_height.unwrap_or(0.0),
        },
        FluidKind::LogLaw => {
            let us = f.friction_velocity.unwrap_or(0.0);
            FluidField::LogLaw(LogLaw {
                friction_velocity: us,
                z0: f
                    .roughness_length
                    .unwrap_or_else(|| LogLaw::roughness_length(us, f.roughness_height.unwrap_or(0.0), f.nu())),
                bed_level: f.bed_level.unwrap_or(0.0),
                displacement: f.displacement.unwrap_or(0.0),
                depth: f.depth,
                nu: f.nu(),
                density: f.density,
            })
        }
    }
}

/// Inserts the resources and spawns the particles of `case` into `world`.
pub fn populate(world: &mut World, case: &Case) {
    let rho_f = case.fluid.density;
    world.insert_resource(Clock::new(case.time.step));
    world.insert_resource(Gravity(vec3(case.gravity)));
    world.insert_resource(FluidProperties { density: rho_f, kinematic_viscosity: case.fluid.nu() });
    world.insert_resource(IntegratorSettings { alpha: case.integrator.crank_nicolson_alpha });
    world.insert_resource(Fault::default());
    world.insert_resource(Fluid(fluid_field(&case.fluid)));
    if let Some(lift) = &case.forces.lift {
        world.insert_resource(LiftModel(lift.spin));
    }
    if let Some(b) = &case.forces.basset {
        world.insert_resource(BassetQuadrature(BassetKernel::new(b.method, case.time.step, b.length() as usize)));
    }

    let forces = &case.forces;
    let needs_fluid = forces.needs_fluid_sample();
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
        if forces.basset.is_some() {
            e.insert(Basset {
                history: Default::default(),
                prefactor: basset_prefactor(g.diameter, rho_f, case.fluid.nu()),
                inertia: 0.0,
                force: Default::default(),
                pending: None,
            });
        }
        if forces.rotational_drag.is_some() {
            e.insert(RotationalDrag::default());
        }
    }
}
