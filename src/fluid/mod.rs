//! Fluid fields for scenes without an LES: each supplies, at a point and time, what the force
//! laws need from the fluid.

use crate::math::Vec3;

/// What the fluid looks like at one particle. The pressure gradient excludes the hydrostatic
/// part, which buoyancy (supplement eq. 7) already carries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidSample {
    /// Fluid velocity U_f [m/s].
    pub velocity: Vec3,
    /// Non-hydrostatic pressure gradient [Pa/m].
    pub pressure_gradient: Vec3,
    /// Divergence of the viscous (and subgrid) stress tensor [Pa/m].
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
    /// Spatially uniform, steady flow at `velocity` [m/s].
    Uniform { velocity: Vec3 },
}

impl FluidField {
    /// The fluid at position `x` [m] and time `t` [s].
    pub fn sample(&self, _x: Vec3, _t: f64) -> FluidSample {
        match self {
            FluidField::Quiescent => FluidSample::default(),
            FluidField::Uniform { velocity } => FluidSample { velocity: *velocity, ..Default::default() },
        }
    }
}
