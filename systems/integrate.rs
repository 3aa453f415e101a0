use super::components::{
    AddedMass, Basset, Drag, FluidAtParticle, FluidReaction, Force, Moving, Position, RotationalDrag, Sphere, Spin,
    Torque, Velocity,
};
use super::contacts::Periodic;
use super::resources::{Clock, FluidProperties, IntegratorSettings};
use super::rows::{TABLES, threads_for, threads_for_heavy};
use super::stability::{Watch, motion_passes, spin_passes};
use super::stage_times::{StageTimes, start, stop};
use super::workers::StepThreads;
use bevy_ecs::prelude::*;
use saltus_kernels::integrate::crank_nicolson::{crank_nicolson_drag_step, theta_position, theta_step};
use saltus_kernels::math::Vec3;

/// What integrating a run of grains reads and writes: one bevy table's slices, or a share of them.
type ParticleRows<'a> = (
    &'a [Sphere],
    &'a [Force],
    &'a mut [Position],
    &'a mut [Velocity],
    Option<&'a [AddedMass]>,
    Option<&'a [Basset]>,
    Option<&'a [FluidAtParticle]>,
    Option<&'a mut [Drag]>,
    Option<&'a mut [FluidReaction]>,
);

/// What a step's update of a grain needs besides the grain.
struct Advance<'a> {
    /// Step [s].
    dt: f64,
    alpha: f64,
    staggered: bool,
    /// Inside a coupling interval: the drag coefficient of its first step is held.
    held_drag: bool,
    /// The fluid's density [kg/m^3] and kinematic viscosity [m^2/s], when there is one.
    fluid: Option<(f64, f64)>,
    periodic: Periodic,
    watch: &'a Watch,
}

impl Advance<'_> {
    /// Advances each grain of `rows` (supplement eqs. 31–34) and says whether all of them pass
    /// the watchdog's test.
    fn rows(&self, rows: ParticleRows) -> bool {
        let (sphere, force, x, u, added, basset, sample, mut drag, mut reaction) = rows;
        let (dt, alpha) = (self.dt, self.alpha);
        let mut passed = true;
        if added.is_none() && basset.is_none() && drag.is_none() && reaction.is_none() {
            // Grains with no drag, added mass or history: a loop with no per-grain test of which
            // of them act (the same arithmetic as the general one below).
            for k in 0..sphere.len() {
                let u_old = u[k].0;
                let u_new = u_old + force[k].0 * (dt / sphere[k].mass);
                u[k].0 = u_new;
                passed &= self.place(&mut x[k], u_old, u_new);
            }
            return passed;
        }
        for k in 0..sphere.len() {
            let inertia = sphere[k].mass + added.map_or(0.0, |a| a[k].mass) + basset.map_or(0.0, |b| b[k].inertia);
            let fluid_velocity = sample.map_or(Vec3::zeros(), |s| s[k].0.velocity);
            let u_old = u[k].0;
            let f = force[k].0;
            let u_new = match (drag.as_deref_mut(), self.fluid) {
                (Some(drag), Some(_)) if self.held_drag => {
                    let k_drag = dt * drag[k].beta / inertia;
                    theta_step(u_old, fluid_velocity, f / inertia, k_drag, dt, alpha)
                }
                (Some(drag), Some((rho, nu))) => {
                    let drag = &mut drag[k];
                    let (law, d) = (drag.law, sphere[k].diameter);
                    let update = crank_nicolson_drag_step(u_old, fluid_velocity, f, inertia, dt, alpha, |slip| {
                        law.beta(slip, d, rho, nu)
                    });
                    drag.beta = update.beta;
                    update.velocity
                }
                _ => u_old + f * (dt / inertia),
            };
            if let Some(r) = reaction.as_deref_mut() {
                // m du/dt is the sum of every force as realised (implicit drag, added-mass and
                // Basset inertia included); the non-reactive explicit ones are the rest of `force`.
                let r = &mut r[k];
                r.force = (u_new - u_old) * (sphere[k].mass / dt) - (f - r.reactive);
            }
            u[k].0 = u_new;
            passed &= self.place(&mut x[k], u_old, u_new);
        }
        passed
    }

    /// Moves a grain at `x` from velocity `u_old` to `u_new` [m/s] over the step, wrapped into
    /// the periodic box; whether it passes the watchdog's test there.
    #[inline(always)]
    fn place(&self, x: &mut Position, u_old: Vec3, u_new: Vec3) -> bool {
        let (dt, x_old) = (self.dt, x.0);
        let x_new =
            if self.staggered { x_old + u_new * dt } else { theta_position(x_old, u_old, u_new, dt, self.alpha) };
        x.0 = self.periodic.wrap(x_new);
        motion_passes(x.0, u_new, &self.watch.walls, self.watch.depth)
    }
}

/// Advances every particle by one step: drag implicit (supplement eqs. 31–34, see
/// [`saltus_kernels::integrate::crank_nicolson`]), the accumulated forces explicit, added mass as inertia.
/// Inside a coupling interval the drag coefficient of the interval's first step is held and the
/// drag stays implicit in the grain's velocity: the theta-step alone, with no re-evaluation.
/// A grain that left the box through a periodic face re-enters through the opposite one, and the
/// watchdog's test runs on the new state (see [`Watch`]): both while it is in registers, rather
/// than in passes of their own over every grain. The grains are shared among the step's threads.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn integrate_particles(
    clock: Res<Clock>,
    settings: Res<IntegratorSettings>,
    fluid: Option<Res<FluidProperties>>,
    periodic: Res<Periodic>,
    mut threads: StepThreads,
    mut watch: ResMut<Watch>,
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
        Moving,
    >,
) {
    let begun = start(&mut times);
    let (workers, threads) = threads.get();
    let advance = Advance {
        dt: clock.dt,
        alpha: settings.alpha,
        staggered: settings.staggered,
        held_drag: !clock.coupling_due(),
        fluid: fluid.map(|p| (p.density, p.kinematic_viscosity)),
        periodic: *periodic,
        watch: &watch,
    };
    let mut passed = true;
    // No system reads change ticks: writing them would only cost a store per component.
    for (sphere, force, mut x, mut u, added, basset, sample, mut drag, mut reaction) in
        q.contiguous_iter_mut().expect(TABLES)
    {
        let n = sphere.len();
        // The drag's implicit update and the history's inertia make a row dear enough to share.
        let share =
            if drag.is_some() || basset.is_some() { threads_for_heavy(n, threads) } else { threads_for(n, threads) };
        let rows = (
            sphere,
            force,
            x.bypass_change_detection(),
            u.bypass_change_detection(),
            added,
            basset,
            sample,
            drag.as_mut().map(|d| d.bypass_change_detection()),
            reaction.as_mut().map(|r| r.bypass_change_detection()),
        );
        let shares = workers.rows(rows, n, share, |r, _| advance.rows(r));
        passed &= shares.into_iter().all(|p| p);
    }
    watch.tripped |= !passed;
    stop(&mut times, begun, |t| &mut t.integrate);
}

/// Advances spins under the accumulated torques, with rotational drag implicit (backward
/// Euler: its relaxation time `rho_p D^2/(60 mu)` is shorter than tau_p, so an explicit update would
/// limit the step). Moment of inertia `m D^2/10` of a solid sphere.
pub fn integrate_spin(
    clock: Res<Clock>,
    mut threads: StepThreads,
    mut watch: ResMut<Watch>,
    mut q: Query<(&Sphere, &Torque, &mut Spin, Option<&RotationalDrag>), Moving>,
) {
    let over_dt = 0.1 / clock.dt;
    let (workers, threads) = threads.get();
    let mut passed = true;
    for (sphere, torque, mut spin, rot) in q.contiguous_iter_mut().expect(TABLES) {
        let n = sphere.len();
        let rows = (sphere, torque, spin.bypass_change_detection(), rot);
        let shares = workers.rows(rows, n, threads_for(n, threads), |(sphere, torque, spin, rot), _| {
            let mut passed = true;
            for k in 0..sphere.len() {
                let i_over_dt = sphere[k].mass * sphere[k].diameter * sphere[k].diameter * over_dt;
                let (w, t) = (&mut spin[k].0, torque[k].0);
                *w = match rot {
                    Some(r) => (*w * i_over_dt + t + r[k].target * r[k].coefficient) / (i_over_dt + r[k].coefficient),
                    None => *w + t / i_over_dt,
                };
                passed &= spin_passes(*w);
            }
            passed
        });
        passed &= shares.into_iter().all(|p| p);
    }
    watch.tripped |= !passed;
}

/// Moves the clock on by one step.
pub fn advance_clock(mut clock: ResMut<Clock>) {
    clock.step += 1;
    clock.time = clock.step as f64 * clock.dt;
}
