//! The fixed-step RK4 core: LTI and nonlinear simulation.

pub mod nonlinear;

pub use nonlinear::{Dynamics, Scalar};
