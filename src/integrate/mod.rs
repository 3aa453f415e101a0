//! Time integration of particle motion.

pub mod crank_nicolson;
