//! Building blocks of the large-eddy simulation of open-channel flow: a staggered grid periodic
//! in x and y with an optionally stretched wall-normal direction, and the direct pressure
//! Poisson solver of the projection step (FFT in the periodic directions, tridiagonal in z), after
//! the recipe of CaNS (Costa 2018, Comput. Math. Appl. 76:1853). The time stepper, closures and
//! coupling build on these.

pub mod grid;
pub mod poisson;
pub mod projection;
pub mod tridiagonal;
