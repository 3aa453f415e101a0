//! Fluid fields for scenes without an LES: each supplies, at a point and time, what the force
//! laws need from the fluid. Every field is an exact solution (or, for the log law, a consistent
//! mean flow) of the incompressible Navier–Stokes equations, so that the pressure gradient, the
//! stress divergence and the material derivative agree: `rho DU/Dt = -grad p + div tau`.

mod log_law;
mod uniform;

pub use log_law::{KARMAN, LogLaw};
pub use uniform::UniformHistory;

use crate::math::Vec3;

/// What the fluid looks like at one particle. The pressure gradient excludes the hydrostatic
/// part, which buoyancy (supplement eq. 7) already carries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidSample {
    /// Fluid velocity U_f [m/s].
    pub velocity: Vec3,
    /// Non-hydrostatic pressure gradient [Pa/m].
    pub pressure_gradient: Vec3,
    /// Divergence of the viscous (and, for mean flows, turbulent) stress tensor [Pa/m].
    pub stress_divergence: Vec3,
    /// Vorticity curl U_f [1/s].
    pub vorticity: Vec3,
    /// Material derivative DU_f/Dt [m/s^2].
    pub material_derivative: Vec3,
}

/// A prescribed fluid field.
#[derive(Clone, Debug, PartialEq)]
pub enum FluidField {
    /// Still fluid.
    Quiescent,
    /// Spatially uniform flow `U(t)`, driven by the pressure gradient `-rho dU/dt`.
    Uniform(UniformHistory),
    /// Steady simple shear `U = (U_0 + S (z - z_0)) e_x` with shear rate `S` [1/s]: vorticity
    /// `S e_y`, no pressure gradient, no stress divergence.
    LinearShear { base_velocity: Vec3, shear_rate: f64, reference_height: f64 },
    /// Mean velocity over a bed: log law with a blended viscous sublayer.
    LogLaw(LogLaw),
}

impl FluidField {
    /// The fluid at position `x` [m] and time `t` [s].
    pub fn sample(&self, x: Vec3, t: f64) -> FluidSample {
        match self {
            FluidField::Quiescent => FluidSample::default(),
            FluidField::Uniform(u) => u.sample(t),
            FluidField::LinearShear { base_velocity, shear_rate, reference_height } => FluidSample {
                velocity: base_velocity + Vec3::x() * (shear_rate * (x.z - reference_height)),
                vorticity: Vec3::y() * *shear_rate,
                ..Default::default()
            },
            FluidField::LogLaw(l) => l.sample(x),
        }
    }
}

crate::persist_fields!(FluidSample { velocity, pressure_gradient, stress_divergence, vorticity, material_derivative });
