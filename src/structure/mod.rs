//! Structure of LTI models: controllability and observability, matrix equations (Lyapunov,
//! Sylvester, Riccati) and Gramians.
//!
//! | task | item |
//! |---|---|
//! | `[B, AB, …]`, `[C; CA; …]` and numerical rank | [`ctrb`], [`obsv`], [`numerical_rank`] |
//! | controllability staircase (Kalman decomposition), uncontrollable modes | [`controllable_staircase`], [`StateSpace::uncontrollable_modes`](crate::StateSpace::uncontrollable_modes) |
//! | PBH test of every mode | [`pbh`], [`ModeTest`] |
//! | `A X + X Aᵀ + Q = 0`, `A X Aᵀ − X + Q = 0`, `A X + X B + C = 0` | [`lyap`], [`dlyap`], [`sylvester`] |
//! | Cholesky factors of Lyapunov solutions (Hammarling) | [`lyapchol`], [`dlyapchol`] |
//! | controllability / observability Gramians and their factors | [`gram`], [`gram_factor`], [`Gramian`] |
//! | algebraic Riccati equations, continuous and discrete | [`care`], [`dare`], [`RiccatiSolution`] |
//! | zero-pole-gain form and its conversions | [`Zpk`], [`TransferFunction::to_zpk`](crate::TransferFunction::to_zpk), [`StateSpace::to_zpk`](crate::StateSpace::to_zpk) |
//! | invariant and transmission zeros of MIMO models | [`StateSpace::zeros`](crate::StateSpace::zeros), [`StateSpace::transmission_zeros`](crate::StateSpace::transmission_zeros) |
//! | Hankel singular values, balanced realisation, balanced truncation / residualisation | [`hsvd`], [`balreal`], [`balred`] |
//! | minimal realisations, with what was removed | [`StateSpace::minreal`](crate::StateSpace::minreal), [`TransferFunction::minreal`](crate::TransferFunction::minreal) |
//!
//! Everything here works on dense real matrices with orthogonal (or unitary) transformations;
//! the modules say which method they use and where it comes from.

pub mod balanced;
pub mod controllability;
pub mod gramian;
pub mod lyapunov;
pub mod minreal;
pub mod riccati;
pub mod zeros;
pub mod zpk;

pub use balanced::{BalancedRealization, ReducedModel, Reduction, balreal, balred, hsvd};
pub use controllability::{
    ModeTest, NumericalRank, Staircase, controllable_staircase, controllable_staircase_with, ctrb,
    numerical_rank, numerical_rank_with, obsv, pbh,
};
pub use gramian::{Gramian, gram, gram_factor};
pub use lyapunov::{dlyap, dlyapchol, lyap, lyapchol, sylvester};
pub use minreal::{MinimalRealization, PoleZeroCancellation};
pub use riccati::{RiccatiSolution, care, dare};
pub use zpk::Zpk;
