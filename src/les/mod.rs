//! Large-eddy simulation of open- and closed-channel flow on a staggered grid periodic in x and
//! y with an optionally stretched wall-normal direction, after the recipe of CaNS (Costa 2018,
//! Comput. Math. Appl. 76:1853): second-order finite differences, low-storage RK3, one pressure
//! projection per substep with a direct FFT + tridiagonal Poisson solver.

pub mod advection;
pub mod channel;
pub mod closures;
#[cfg(feature = "mpi")]
pub mod distributed_channel;
#[cfg(feature = "mpi")]
pub mod distributed_coupling;
#[cfg(feature = "mpi")]
pub mod distributed_halo;
#[cfg(feature = "mpi")]
pub mod distributed_poisson;
pub mod exact_sum;
pub mod fluid_fraction;
pub mod gradient;
pub mod grid;
pub mod initial;
pub mod interpolation;
pub mod parallel;
pub mod pencils;
pub mod poisson;
pub mod projection;
pub mod resolved_fraction;
pub mod restart;
pub mod sample;
pub mod stationary;
pub mod statistics;
pub mod stress;
pub mod wall_model;
pub mod walls;

pub use channel::{ChannelFlow, Driving};
pub use closures::Closure;
pub use grid::Grid;
pub use projection::Velocity;
pub use walls::{Wall, Walls};
