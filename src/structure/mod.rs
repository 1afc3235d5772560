//! Structure of LTI models: matrix equations (Lyapunov, Sylvester) and Gramians.
//!
//! | task | item |
//! |---|---|
//! | `A X + X Aᵀ + Q = 0`, `A X Aᵀ − X + Q = 0`, `A X + X B + C = 0` | [`lyap`], [`dlyap`], [`sylvester`] |
//! | Cholesky factors of Lyapunov solutions (Hammarling) | [`lyapchol`], [`dlyapchol`] |
//! | controllability / observability Gramians and their factors | [`gram`], [`gram_factor`], [`Gramian`] |
//!
//! Everything here works on dense real matrices; the solvers reduce A to its complex Schur form
//! once (see [`lyapunov`] for the methods and their references).

pub mod gramian;
pub mod lyapunov;

pub use gramian::{Gramian, gram, gram_factor};
pub use lyapunov::{dlyap, dlyapchol, lyap, lyapchol, sylvester};
