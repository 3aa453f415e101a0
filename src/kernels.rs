//! The kernels of saltus (the `saltus-kernels` crate, manifest in `src/kernels/`): force laws,
//! the Hertz–Mindlin contact law, the Crank–Nicolson update, prescribed fluid fields, the LES
//! solver, quadratures and special functions. Plain functions and solvers on plain numbers and
//! vectors, unit-tested beside the code; this crate depends on no case schema, no ECS and no
//! command line, so the compiler keeps them out (the `saltus` crate builds kernels from a case).
//!
//! All quantities are f64 in SI units.

pub mod contact;
pub mod derived;
pub mod fluid;
pub mod forces;
pub mod integrate;
pub mod les;
pub mod math;
pub mod persist;
pub mod rng;
pub mod special;
pub mod surface;
pub mod validation;
