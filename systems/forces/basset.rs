use super::registry::ForceModel;
use crate::forces::basset::{BassetKernel, basset_prefactor};
use crate::math::Vec3;
use crate::systems::components::{Basset, FluidAtParticle, FluidReaction, Force, Position, Velocity};
use crate::systems::resources::{BassetQuadrature, Clock, Fluid, IntegratorSettings};
use bevy_ecs::prelude::*;

/// Basset history force (supplement eq. 17). Records the slip at the start of the step (fluid
/// sampled at the particle's position and time), then applies the force at the integrator's time
/// level `t_n + alpha h`, blending the force known at the last record with the one at the next:
/// `(1 - beta) F_B(t_n) + beta F_B(t_n+1)`, the newest history term of `F_B(t_n+1)` implicit (as
/// inertia) and the rest explicit. The newest fluid-velocity increment along the path is taken as
/// `h DU/Dt`. `beta` is [`BassetKernel::blend`](crate::forces::basset::BassetKernel::blend):
/// evaluating the history force at the step's end alone would be a first-order time-level error
/// under Crank–Nicolson. The initial-slip term enters as its exact mean over the step
/// ([`BassetHistory::jump_correction`](crate::forces::basset::BassetHistory::jump_correction)).
pub fn basset_system(
    quad: Res<BassetQuadrature>,
    settings: Res<IntegratorSettings>,
    clock: Res<Clock>,
    fluid: Option<Res<Fluid>>,
    mut q: Query<(&Position, &Velocity, &FluidAtParticle, &mut Basset, &mut Force, Option<&mut FluidReaction>)>,
) {
    let k = &quad.0;
    let implicit = k.implicit_weight() * k.h;
    for (x, u, sample, mut b, mut f, reaction) in &mut q {
        let b = &mut *b;
        // A prescribed field is sampled exactly at the step's start; a resolved flow (no `Fluid`
        // resource) is sampled once per fluid step, at the step's start already.
        let fluid_velocity = fluid.as_ref().map_or(sample.0.velocity, |f| f.0.sample(x.0, clock.time).velocity);
        let slip = fluid_velocity - u.0;
        let increment = b.history.record(k, slip);
        // Force at t_n, known once w_n is; at t = 0 the initial-slip term is left to the jump
        // correction (it is unbounded there) and nothing else acts yet.
        let f_now = match (b.pending, increment) {
            (Some(e), Some(dw)) => (e + dw * k.implicit_weight()) * b.prefactor,
            _ => Vec3::zeros(),
        };
        let beta = k.blend(settings.alpha);
        let e_next = b.history.explicit_integral(k);
        b.pending = Some(e_next);
        b.inertia = beta * b.prefactor * implicit;
        b.force = f_now * (1.0 - beta)
            + (e_next + sample.0.material_derivative * implicit) * (beta * b.prefactor)
            + b.history.jump_correction(k, beta) * b.prefactor;
        f.0 += b.force;
        if let Some(mut r) = reaction {
            r.reactive += b.force;
        }
    }
}

/// Basset history: a history per moving grain and the quadrature's weights; returns its
/// reaction.
pub const MODEL: ForceModel = ForceModel {
    key: "basset",
    samples_fluid: true,
    reactive: true,
    on: |f| f.basset.is_some(),
    system: |s, slot| {
        s.add_systems(basset_system.in_set(slot));
    },
    resources: |world, case| {
        let b = case.forces.basset.as_ref().expect("Basset is on");
        // The history records once per particle step: its weights are for the DEM step, which
        // a resolved flow's fluid step holds `dem_substeps` times.
        world.insert_resource(BassetQuadrature(BassetKernel::new(b.method, case.dem_step(), b.length() as usize)));
    },
    components: |e, case, g| {
        e.insert(Basset {
            history: Default::default(),
            prefactor: basset_prefactor(g.diameter, case.fluid.density, case.fluid.nu()),
            inertia: 0.0,
            force: Default::default(),
            pending: None,
        });
    },
    // Over the first step the initial-slip term's mean, 2 w(0)/sqrt(dt), acts.
    initial: |s| {
        let (d, fl) = (s.grain.diameter, &s.case.fluid);
        2.0 * basset_prefactor(d, fl.density, fl.nu()) * s.slip.norm() / s.case.dem_step().sqrt()
    },
};
