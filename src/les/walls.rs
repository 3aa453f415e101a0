//! Wall conditions at the bottom (z = 0) and top (z = H) of the channel. Horizontal velocities
//! live at cell centres in z, so each wall is imposed through a ghost value mirrored across the
//! wall face; the wall-normal velocity lives on the faces and is zero at both walls.

/// One wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wall {
    /// No slip: the fluid moves with the wall, at `velocity` [m/s] (x, y).
    NoSlip { velocity: [f64; 2] },
    /// Free slip (zero shear): the free surface of an open channel, as a rigid lid.
    FreeSlip,
    /// The zero plane of a bed of grains the grid does not resolve, at rest: its shear stress is
    /// that of the rough-wall law of sand roughness `roughness` [m] under the velocity of the
    /// level `sample` cells from the wall (0: the adjacent cell; higher, the matching height in
    /// the log layer of Kawai & Larsson 2012) in a fluid of kinematic viscosity `nu` [m^2/s]
    /// (the law's smooth part) ([`super::wall_model`]); read across for sampling and gradients
    /// as a resting no-slip wall, so that the flow vanishes at the zero plane as the law's does.
    Rough { roughness: f64, nu: f64, sample: usize },
}

impl Wall {
    /// A wall at rest.
    pub const RESTING: Wall = Wall::NoSlip { velocity: [0.0, 0.0] };

    /// Ghost value of horizontal component `c` (0: u, 1: v) mirrored across the wall from the
    /// adjacent cell value `inner`: linear interpolation between the two then meets the wall
    /// condition exactly at the wall face.
    #[inline]
    pub fn ghost(&self, c: usize, inner: f64) -> f64 {
        match self {
            Wall::NoSlip { velocity } => 2.0 * velocity[c] - inner,
            Wall::Rough { .. } => -inner,
            Wall::FreeSlip => inner,
        }
    }

    /// The ghosts of component `c` of a row of values next to this wall, into `out` (of the
    /// row's length).
    #[inline]
    pub fn ghost_row(&self, c: usize, inner: &[f64], out: &mut [f64]) {
        for (g, &x) in out.iter_mut().zip(inner) {
            *g = self.ghost(c, x);
        }
    }

    /// Whether this wall holds the fluid (so that wall units and damping refer to it).
    pub fn is_no_slip(&self) -> bool {
        matches!(self, Wall::NoSlip { .. } | Wall::Rough { .. })
    }
}

/// Both walls of the channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walls {
    pub bottom: Wall,
    pub top: Wall,
}

impl Walls {
    /// Open channel: resting bed, free surface.
    pub const OPEN: Walls = Walls { bottom: Wall::RESTING, top: Wall::FreeSlip };
    /// Closed channel: two resting walls.
    pub const CLOSED: Walls = Walls { bottom: Wall::RESTING, top: Wall::RESTING };

    /// Distance [m] from height `z` to the nearest no-slip wall of a channel of height `h`
    /// (infinite when neither holds the fluid).
    pub fn wall_distance(&self, z: f64, h: f64) -> f64 {
        let b = if self.bottom.is_no_slip() { z } else { f64::INFINITY };
        let t = if self.top.is_no_slip() { h - z } else { f64::INFINITY };
        b.min(t)
    }
}
