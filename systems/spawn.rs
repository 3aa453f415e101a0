//! Builds the world of a case: resources, then one entity per grain carrying only the
//! components that the case's forces need.

use super::components::*;
use super::contacts::{CellList, ContactModel, Periodic, RapierScene, SurfaceModel, SurfaceScene};
use super::resources::*;
use crate::contacts::model::{WallModel, WetDamping, moduli};
use crate::forces::registry;
use bevy_ecs::prelude::*;
use saltus_kernels::contact::{ContactLaw, ElasticMaterial};
use saltus_kernels::math::{sphere_volume, vec3};
use saltus_scene::bed::GrainSpec;
use saltus_scene::case::{Case, ContactsSpec, Detection, FluidKind};

/// The contact law and walls of a case.
pub fn contact_model(case: &Case, k: &ContactsSpec) -> ContactModel {
    // The case validator has already refused coefficients out of range, naming the key.
    let law = ContactLaw::from_coefficients(k.restitution, k.friction, k.rolling_friction, k.normal_floor)
        .expect("contact coefficients validated with the case");
    let grain = ElasticMaterial { youngs_modulus: k.youngs_modulus, poisson_ratio: k.poisson_ratio };
    let walls = case
        .walls
        .iter()
        .map(|w| {
            let wall = w
                .youngs_modulus
                .zip(w.poisson_ratio)
                .map(|(e, nu)| ElasticMaterial { youngs_modulus: e, poisson_ratio: nu });
            WallModel {
                point: vec3(w.point),
                normal: vec3(w.normal).normalize(),
                moduli: moduli(&grain, wall.as_ref()),
            }
        })
        .collect();
    let threads = saltus_scene::case::Case::thread_count(k.threads);
    let wet = (k.restitution_model == saltus_kernels::contact::RestitutionModel::Stokes).then(|| WetDamping {
        dry: k.restitution,
        viscosity: case.fluid.density * case.fluid.nu(),
        table: saltus_kernels::contact::RealisedRestitution::new(),
    });
    ContactModel {
        law,
        moduli: moduli(&grain, Some(&grain)),
        walls,
        max_overlap_ratio: MAX_OVERLAP_RATIO,
        threads,
        wet,
    }
}

/// Rapier's scene of the case's surfaces, for its moving `bodies` (id, centre [m], diameter [m],
/// fixed).
fn surface_scene(
    case: &Case,
    k: &ContactsSpec,
    bodies: &[(u32, saltus_kernels::math::Vec3, f64, bool)],
    periodic: &Periodic,
) -> SurfaceScene {
    let grain = ElasticMaterial { youngs_modulus: k.youngs_modulus, poisson_ratio: k.poisson_ratio };
    let mut shapes = Vec::new();
    let mut models = Vec::new();
    for s in &case.surfaces {
        let surface = s.loaded.clone().expect("surfaces are loaded with the case");
        let material = s
            .youngs_modulus
            .zip(s.poisson_ratio)
            .map(|(e, nu)| ElasticMaterial { youngs_modulus: e, poisson_ratio: nu });
        let curvature_radius = match surface.geometry {
            saltus_kernels::surface::Geometry::Ball { radius } => radius,
            _ => f64::INFINITY,
        };
        models.push(SurfaceModel { moduli: moduli(&grain, material.as_ref()), curvature_radius });
        shapes.push(surface);
    }
    let moving: Vec<_> = bodies.iter().filter(|b| !b.3).map(|b| (b.0, b.1, b.2)).collect();
    SurfaceScene::new(&shapes, models, &moving, periodic)
}

/// What the case's forces and coupling ask of every grain's components, worked out once for
/// all the grains a world spawns.
#[derive(Clone, Copy, Debug)]
pub struct GrainKit {
    two_way: bool,
    bed_is_wall: bool,
    needs_fluid: bool,
    returns_reaction: bool,
    holds_forces: bool,
}

impl GrainKit {
    pub fn of(case: &Case) -> GrainKit {
        let les = case.fluid.les.as_ref().filter(|_| case.fluid.kind == FluidKind::Les);
        let two_way = les.is_some_and(|s| s.coupling == saltus_scene::case::CouplingKind::TwoWay);
        GrainKit {
            two_way,
            bed_is_wall: les.is_some_and(|s| s.bed_is_wall()),
            needs_fluid: registry::needs_fluid_sample(&case.forces),
            returns_reaction: two_way && registry::returns_reaction(&case.forces),
            holds_forces: registry::holds_forces(case),
        }
    }
}

/// Spawns grain `id` of `case` as `g` gives it, with the components the case's forces and
/// coupling need (`kit`, of the same case) and nothing else; the world's resources must be in
/// place (`populate`). An MPI rank spawns so the grains that come into its reach during a run,
/// then writes their records.
pub fn spawn_grain(world: &mut World, case: &Case, kit: &GrainKit, id: u32, g: &GrainSpec) -> Entity {
    let forces = &case.forces;
    let periodic = *world.resource::<Periodic>();
    let sphere = Sphere { diameter: g.diameter, density: g.density, mass: g.density * sphere_volume(g.diameter) };
    let mut e = world.spawn((
        ParticleId(id),
        sphere,
        Position(periodic.wrap(vec3(g.position))),
        Velocity(vec3(g.velocity)),
        Spin(vec3(g.spin)),
        Force::default(),
        Torque::default(),
    ));
    if g.fixed {
        // A bed grain never moves: it needs the fluid only to return its drag to a
        // two-way coupled flow, and nothing else (no history, lift, added mass or spin).
        e.insert(Fixed);
        if let (true, false, Some(drag)) = (kit.two_way, kit.bed_is_wall, &forces.drag) {
            e.insert((
                FluidAtParticle::default(),
                FluidReaction::default(),
                Drag { law: drag.law, beta: 0.0 },
                BedStencils::default(),
            ));
        }
        return e.id();
    }
    if kit.needs_fluid {
        e.insert(FluidAtParticle::default());
    }
    if kit.returns_reaction {
        e.insert(FluidReaction::default());
    }
    for m in registry::enabled(forces) {
        (m.components)(&mut e, case, g);
    }
    if kit.holds_forces {
        e.insert(super::forces::held::HeldForce::default());
    }
    e.id()
}

/// Overlap, as a fraction of the smaller radius, at which a run is stopped as unstable.
pub const MAX_OVERLAP_RATIO: f64 = 0.5;

/// Inserts the resources and spawns the particles of `case` into `world`. Fails only where a
/// file the case names can no longer be read (a field to load), with a message naming its key.
pub fn populate(world: &mut World, case: &Case) -> Result<(), String> {
    let rho_f = case.fluid.density;
    world.insert_resource(Clock {
        fluid_every: case.time.dem_substeps.max(1) as u64,
        coupling_every: case.coupling_every(),
        ..Clock::new(case.dem_step())
    });
    world.insert_resource(Gravity(vec3(case.gravity)));
    world.insert_resource(FluidProperties { density: rho_f, kinematic_viscosity: case.fluid.nu() });
    world.insert_resource(IntegratorSettings {
        alpha: case.integrator.crank_nicolson_alpha,
        staggered: case.contacts.is_some(),
    });
    let periodic =
        Periodic { x: case.domain.periodic_x.map(|[a, b]| (a, b)), y: case.domain.periodic_y.map(|[a, b]| (a, b)) };
    world.insert_resource(periodic);
    world.insert_resource(Fault::default());
    let grains = case.grains();
    let les = case.fluid.les.as_ref().filter(|_| case.fluid.kind == FluidKind::Les);
    match les {
        Some(spec) => {
            let mut les = super::les_flow::les_flow(
                spec,
                rho_f,
                case.fluid.nu(),
                case.fluid.les_kernel(grains.first().map(|g| g.diameter)),
            )?;
            use saltus_scene::case::FluidFractionKind;
            if spec.fluid_fraction != FluidFractionKind::None {
                let fixed = || grains.iter().filter(|g| g.fixed);
                let g = &les.flow.grid;
                if spec.fluid_fraction == FluidFractionKind::Resolved {
                    let bed = fixed().map(|g| (g.position, 0.5 * g.diameter));
                    let eps = saltus_kernels::les::resolved_fraction::ResolvedFraction::of_spheres(g, bed)
                        .map_err(|e| format!("`fluid.les.fluid_fraction` = \"resolved\": {e}"))?;
                    les.flow.set_resolved_fraction(eps);
                } else {
                    let bed = fixed().map(|g| (g.position[2], 0.5 * g.diameter));
                    let eps = saltus_kernels::les::fluid_fraction::FluidFraction::of_spheres(g, bed)
                        .map_err(|e| format!("`fluid.les.fluid_fraction` = \"plane_averaged\": {e}"))?;
                    les.flow.set_fluid_fraction(Some(eps));
                }
                // The start field must satisfy the filtered continuity equation.
                if spec.load.is_none() {
                    les.flow.make_solenoidal();
                }
                les.derived = saltus_kernels::les::sample::Derived::of(&les.flow);
            }
            world.insert_resource(les)
        }
        None => world.insert_resource(Fluid(case.fluid.field())),
    }
    for m in registry::enabled(&case.forces) {
        (m.resources)(world, case);
    }

    if let Some(k) = &case.contacts {
        let model = contact_model(case, k);
        let bodies: Vec<_> = grains
            .iter()
            .enumerate()
            .map(|(i, g)| (i as u32, periodic.wrap(vec3(g.position)), g.diameter, g.fixed))
            .collect();
        match k.detection {
            Detection::Rapier => world.insert_resource(RapierScene::new(&bodies, model.walls.len(), &periodic, k.skin)),
            Detection::Cells => world.insert_resource(CellList::new(&bodies, &model.walls, &periodic, k.skin)),
        }
        if !case.surfaces.is_empty() {
            world.insert_resource(surface_scene(case, k, &bodies, &periodic));
        }
        world.insert_resource(model);
        world.init_resource::<super::contacts::DashpotRates>();
    }
    world.init_resource::<super::workers::Workers>();
    let watch = super::stability::Watch::of(world.get_resource(), world.get_resource());
    world.insert_resource(watch);
    if let Some(stats) = super::statistics::Saltation::of(case) {
        world.insert_resource(stats);
        world.insert_resource(super::contacts::ContactTally::default());
    }
    let kit = GrainKit::of(case);
    for (i, g) in grains.iter().enumerate() {
        spawn_grain(world, case, &kit, i as u32, g);
    }
    Ok(())
}
