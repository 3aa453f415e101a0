//! Per-particle components. Units are SI; every vector is in the world frame.

use bevy_ecs::prelude::{Component, Without};
use saltus_kernels::fluid::FluidSample;
use saltus_kernels::forces::drag::DragLaw;
use saltus_kernels::math::Vec3;

/// Stable particle number, used in the output and in error messages.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParticleId(pub u32);

/// Centre position [m].
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Position(pub Vec3);

/// Translational velocity [m/s].
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity(pub Vec3);

/// Angular velocity [rad/s].
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Spin(pub Vec3);

/// A spherical grain.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Diameter [m].
    pub diameter: f64,
    /// Density [kg/m^3].
    pub density: f64,
    /// Mass [kg], derived from the two above at spawn.
    pub mass: f64,
}

/// Sum of the explicit forces on the particle this step [N]; cleared at the start of each step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Force(pub Vec3);

/// Sum of the torques on the particle this step [N m]; cleared at the start of each step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Torque(pub Vec3);

/// The fluid at the particle, sampled once per step. Present only when a fluid force is on.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidAtParticle(pub FluidSample);

/// Drag, treated implicitly by the Crank–Nicolson update. Present only when drag is on.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    pub law: DragLaw,
    /// Linear drag coefficient [kg/s]: `F_d = beta (U_f - u_p)`. The drag system sets it from the
    /// slip at the start of the step; the integrator refines it at the step's averaged slip.
    pub beta: f64,
}

/// Added-mass inertia `C_m rho_f V_p` [kg] (supplement eq. 16), carried on the left-hand side of
/// the equation of motion. Present only when added mass is on.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct AddedMass {
    /// Added-mass coefficient C_m (dimensionless).
    pub coefficient: f64,
    /// `C_m rho_f V_p` [kg].
    pub mass: f64,
}

/// Basset history of one particle (supplement eqs. 17–21). Present only when Basset is on.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Basset {
    pub history: saltus_kernels::forces::basset::BassetHistory,
    /// `(3/2) D^2 sqrt(pi rho_f mu)` [kg s^-1/2].
    pub prefactor: f64,
    /// Inertia of the implicit newest history term [kg], set each step.
    pub inertia: f64,
    /// Explicit part of the Basset force this step [N] (kept for output and diagnostics).
    pub force: Vec3,
    /// Explicit history integral at the end of the record interval last begun [m s^-3/2];
    /// with the increment recorded next it gives the Basset force at that time.
    pub pending: Option<Vec3>,
    /// The parts of the force fixed at the last record and held until the next [N]: the
    /// blended force at the record, `(1 - beta) F_B(t_J)`, and the initial-slip term's
    /// correction to its mean over the interval.
    pub held: (Vec3, Vec3),
    /// The prescribed flow's velocity at the grain at the last record [m/s], which the slip
    /// takes until the next when the fluid forces are held over a coupling interval.
    pub fluid_at_record: Vec3,
}

/// Viscous torque toward half the fluid vorticity, treated implicitly by the spin update.
/// Present only when rotational drag is on.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct RotationalDrag {
    /// `pi mu D^3` [N m s].
    pub coefficient: f64,
    /// Half the fluid vorticity at the particle [rad/s].
    pub target: Vec3,
}

/// A grain that takes part in contacts but never moves (bed grains).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Fixed;

/// A copy of a grain that another MPI rank owns, near this rank's brick: it takes part in the
/// contacts of this rank's grains, and its motion is its owner's, copied after every step
/// (`share.rs`); no system here moves it.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ghost;

/// A grain that this MPI rank neither owns nor holds as a ghost: its record here is stale, and
/// neither the contacts nor the integrators read it.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Away;

/// The grains a step moves: not fixed, and this rank's own (in one process, every moving grain).
pub type Moving = (Without<Fixed>, Without<Ghost>, Without<Away>);

/// The moving grains whose records are current here: this rank's own and its ghosts.
pub type Held = (Without<Fixed>, Without<Away>);

/// The fixed grains a rank owns (every fixed grain, in one process).
pub type OwnedFixed = (bevy_ecs::query::With<Fixed>, Without<Ghost>, Without<Away>);

/// A fixed grain's velocity stencils (u, v, w locations) in a two-way coupled LES, built on
/// first use and kept: the grain never moves, so its sampling and spreading weights never change.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct BedStencils(pub Option<[Vec<saltus_kernels::les::interpolation::Entry>; 3]>);

impl BedStencils {
    /// Bytes the built stencils hold on the heap [B].
    pub fn heap_bytes(&self) -> usize {
        self.0.as_ref().map_or(0, |s| s.iter().map(|v| v.capacity()).sum::<usize>())
            * std::mem::size_of::<saltus_kernels::les::interpolation::Entry>()
    }
}

/// The fluid force on a grain that the resolved flow feels back in two-way coupling [N]:
/// drag, lift, added mass and Basset history, as realised by the update. The undisturbed-flow
/// forces (pressure gradient, viscous stress, buoyancy) are left out: without a volume fraction
/// the flow already carries them over the volume the grain occupies (point-particle coupling,
/// Maxey & Riley 1983; Eaton 2009). Fixed bed grains return their steady drag only. Present
/// only with `coupling = "two_way"`.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidReaction {
    /// Explicit reactive forces added this step (lift, added mass, Basset) [N].
    pub reactive: Vec3,
    /// Total reactive force of the last step [N], set by the integrator.
    pub force: Vec3,
    /// Sum of `force dt` over the current fluid interval [N s].
    pub impulse: Vec3,
}

saltus_kernels::persist_fields!(Position { 0 });
saltus_kernels::persist_fields!(Velocity { 0 });
saltus_kernels::persist_fields!(Spin { 0 });
saltus_kernels::persist_fields!(Force { 0 });
saltus_kernels::persist_fields!(Torque { 0 });
saltus_kernels::persist_fields!(FluidAtParticle { 0 });
// The law and the grain's properties come from the case; beta is the last evaluation.
saltus_kernels::persist_fields!(Drag { beta });
saltus_kernels::persist_fields!(Basset { history, force, pending, held, fluid_at_record });
saltus_kernels::persist_fields!(RotationalDrag { coefficient, target });
saltus_kernels::persist_fields!(FluidReaction { reactive, force, impulse });
