use super::components::{AddedMass, Drag, FluidAtParticle, Force, Position, Sphere, Velocity};
use super::resources::{Clock, FluidProperties, IntegratorSettings};
use crate::integrate::crank_nicolson::{crank_nicolson_drag_step, theta_position};
use crate::math::Vec3;
use bevy_ecs::prelude::*;

/// Advances every particle by one step: drag implicit (supplement eqs. 31–34, see
/// [`crate::integrate::crank_nicolson`]), the accumulated forces explicit, added mass as inertia.
pub fn integrate_particles(
    clock: Res<Clock>,
    settings: Res<IntegratorSettings>,
    fluid: Option<Res<FluidProperties>>,
    mut q: Query<(
        &Sphere,
        &Force,
        &mut Position,
        &mut Velocity,
        Option<&AddedMass>,
        Option<&FluidAtParticle>,
        Option<&mut Drag>,
    )>,
) {
    let (dt, alpha) = (clock.dt, settings.alpha);
    for (sphere, force, mut x, mut u, added, sample, drag) in &mut q {
        let inertia = sphere.mass + added.map_or(0.0, |a| a.mass);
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
        u.0 = u_new;
        x.0 = theta_position(x.0, u_old, u_new, dt, alpha);
    }
}

/// Moves the clock on by one step.
pub fn advance_clock(mut clock: ResMut<Clock>) {
    clock.step += 1;
    clock.time = clock.step as f64 * clock.dt;
}
