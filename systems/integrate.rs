use super::components::{
    AddedMass, Basset, Drag, Fixed, FluidAtParticle, FluidReaction, Force, Position, RotationalDrag, Sphere, Spin,
    Torque, Velocity,
};
use super::resources::{Clock, FluidProperties, IntegratorSettings};
use super::stage_times::{StageTimes, start, stop};
use crate::integrate::crank_nicolson::{crank_nicolson_drag_step, theta_position};
use crate::math::Vec3;
use bevy_ecs::prelude::*;

/// Advances every particle by one step: drag implicit (supplement eqs. 31–34, see
/// [`crate::integrate::crank_nicolson`]), the accumulated forces explicit, added mass as inertia.
pub fn integrate_particles(
    clock: Res<Clock>,
    settings: Res<IntegratorSettings>,
    fluid: Option<Res<FluidProperties>>,
    mut times: Option<ResMut<StageTimes>>,
    mut q: Query<
        (
            &Sphere,
            &Force,
            &mut Position,
            &mut Velocity,
            Option<&AddedMass>,
            Option<&Basset>,
            Option<&FluidAtParticle>,
            Option<&mut Drag>,
            Option<&mut FluidReaction>,
        ),
        Without<Fixed>,
    >,
) {
    let begun = start(&mut times);
    let (dt, alpha) = (clock.dt, settings.alpha);
    for (sphere, force, mut x, mut u, added, basset, sample, drag, reaction) in &mut q {
        let inertia = sphere.mass + added.map_or(0.0, |a| a.mass) + basset.map_or(0.0, |b| b.inertia);
        let fluid_velocity = sample.map_or(Vec3::zeros(), |s| s.0.velocity);
        let u_old = u.0;
        let u_new = match (drag, &fluid) {
            (Some(mut drag), Some(props)) => {
                let (law, d, rho, nu) = (drag.law, sphere.diameter, props.density, props.kinematic_viscosity);
                let update = crank_nicolson_drag_step(u_old, fluid_velocity, force.0, inertia, dt, alpha, |slip| {
                    law.beta(slip, d, rho, nu)
                });
                drag.beta = update.beta;
                update.velocity
            }
            _ => u_old + force.0 * (dt / inertia),
        };
        if let Some(mut r) = reaction {
            // m du/dt is the sum of every force as realised (implicit drag, added-mass and
            // Basset inertia included); the non-reactive explicit ones are the rest of `force`.
            r.force = (u_new - u_old) * (sphere.mass / dt) - (force.0 - r.reactive);
        }
        // No system reads change ticks: writing them would only cost a store per component.
        u.bypass_change_detection().0 = u_new;
        let x = x.bypass_change_detection();
        x.0 = if settings.staggered { x.0 + u_new * dt } else { theta_position(x.0, u_old, u_new, dt, alpha) };
    }
    stop(&mut times, begun, |t| &mut t.integrate);
}

/// Advances spins under the accumulated torques, with rotational drag implicit (backward
/// Euler: its relaxation time `rho_p D^2/(60 mu)` is shorter than tau_p, so an explicit update would
/// limit the step). Moment of inertia `m D^2/10` of a solid sphere.
pub fn integrate_spin(
    clock: Res<Clock>,
    mut q: Query<(&Sphere, &Torque, &mut Spin, Option<&RotationalDrag>), Without<Fixed>>,
) {
    let over_dt = 0.1 / clock.dt;
    for (sphere, torque, mut spin, rot) in &mut q {
        let i_over_dt = sphere.mass * sphere.diameter * sphere.diameter * over_dt;
        let spin = &mut spin.bypass_change_detection().0;
        *spin = match rot {
            Some(r) => (*spin * i_over_dt + torque.0 + r.target * r.coefficient) / (i_over_dt + r.coefficient),
            None => *spin + torque.0 / i_over_dt,
        };
    }
}

/// Moves the clock on by one step.
pub fn advance_clock(mut clock: ResMut<Clock>) {
    clock.step += 1;
    clock.time = clock.step as f64 * clock.dt;
}
