use super::registry::ForceModel;
use crate::forces::basset::{BassetKernel, basset_prefactor};
use crate::math::Vec3;
use crate::systems::components::{Basset, FluidAtParticle, FluidReaction, Force, Position, Velocity};
use crate::systems::resources::{BassetQuadrature, Clock, Fluid, IntegratorSettings};
use bevy_ecs::prelude::*;

/// Basset history force (supplement eq. 17). Records the slip (fluid sampled at the particle's
/// position and time) at the start of every `record_every`-th step, then applies the force at the
/// integrator's time level, blending the force known at the last record with the one at the
/// next: `(1 - beta) F_B(t_J) + beta F_B(t_J+1)`. In `F_B(t_J+1)` the newest increment, from the
/// record to the end of this step, is the slip change since the record (explicit) plus this
/// step's (its particle part implicit, as inertia; the fluid's `h DU/Dt`). With records every
/// step this is the scheme of the window and Grünwald weights; with sparser records the window's
/// sum is taken once per record and held. `beta` is
/// [`BassetKernel::blend`](crate::forces::basset::BassetKernel::blend): evaluating the history
/// force at the step's end alone would be a first-order time-level error under Crank–Nicolson.
/// The initial-slip term enters as its exact mean over the record interval
/// ([`BassetHistory::jump_correction`](crate::forces::basset::BassetHistory::jump_correction)).
pub fn basset_system(
    quad: Res<BassetQuadrature>,
    settings: Res<IntegratorSettings>,
    clock: Res<Clock>,
    fluid: Option<Res<Fluid>>,
    mut q: Query<(&Position, &Velocity, &FluidAtParticle, &mut Basset, &mut Force, Option<&mut FluidReaction>)>,
) {
    let k = &quad.kernel;
    let (h, c0) = (quad.dem_step, k.implicit_weight());
    // Records every `every` DEM steps: this step is the `j`-th of its record interval.
    let j = clock.step % quad.every;
    let beta = k.blend(settings.alpha);
    // The slip change since the record, over (j + 1) of the interval's `every` DEM steps, is
    // extrapolated to the whole interval, as the newest increment the weights were made for:
    // the interval then receives the impulse of the every-step scheme at the record interval
    // (weighting the partial change by its own ramp's weight instead, exact for that ramp, breaks
    // the compensation between the newest increment's and the next one's blended point values,
    // and the impulsive start settles 3.6 % low at 5 tau_A).
    let ramp = c0 * (quad.every as f64 / (j + 1) as f64);
    // The fluid's share of this step's slip change, per DU/Dt (the change up to the step's
    // start is in the slip itself).
    let implicit_now = ramp * h;
    for (x, u, sample, mut b, mut f, reaction) in &mut q {
        let b = &mut *b;
        // A prescribed field is sampled exactly at the step's start; a resolved flow (no `Fluid`
        // resource) is sampled once per fluid step, at the step's start already.
        let fluid_velocity = fluid.as_ref().map_or(sample.0.velocity, |f| f.0.sample(x.0, clock.time).velocity);
        let slip = fluid_velocity - u.0;
        if j == 0 {
            let increment = b.history.record(k, slip);
            // Force at t_J, known once w_J is; at t = 0 the initial-slip term is left to the jump
            // correction (it is unbounded there) and nothing else acts yet.
            let f_now = match (b.pending, increment) {
                (Some(e), Some(dw)) => (e + dw * c0) * b.prefactor,
                _ => Vec3::zeros(),
            };
            b.pending = Some(b.history.explicit_integral(k));
            b.held = (f_now * (1.0 - beta), b.history.jump_correction(k, beta) * b.prefactor);
        }
        let e_next = b.pending.unwrap_or_default();
        // The slip change since the record enters the newest increment, whose last DEM step is
        // implicit (as inertia); zero at a record step.
        let since = slip - b.history.last_slip();
        b.inertia = beta * b.prefactor * implicit_now;
        b.force = b.held.0
            + (e_next + since * ramp + sample.0.material_derivative * implicit_now) * (beta * b.prefactor)
            + b.held.1;
        f.bypass_change_detection().0 += b.force;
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
        let every = b.record_every.max(1);
        world.insert_resource(BassetQuadrature {
            kernel: BassetKernel::new(b.method, every as f64 * case.dem_step(), b.length() as usize),
            every,
            dem_step: case.dem_step(),
        });
    },
    components: |e, case, g| {
        e.insert(Basset {
            history: Default::default(),
            prefactor: basset_prefactor(g.diameter, case.fluid.density, case.fluid.nu()),
            inertia: 0.0,
            force: Default::default(),
            pending: None,
            held: Default::default(),
        });
    },
    // Over the first record interval the initial-slip term's mean, 2 w(0)/sqrt(H), acts.
    initial: |s| {
        let (d, fl) = (s.grain.diameter, &s.case.fluid);
        let every = s.case.forces.basset.as_ref().map_or(1, |b| b.record_every.max(1));
        2.0 * basset_prefactor(d, fl.density, fl.nu()) * s.slip.norm() / (every as f64 * s.case.dem_step()).sqrt()
    },
};
