//! The crate's private numerics: everything that is linear algebra or floating-point
//! arithmetic rather than a control concept. Not part of the public API; the LTI types build
//! on it and nothing in it knows about them.
//!
//! | file | job |
//! |---|---|
//! | `tolerance` | every tolerance of the crate, named, with its reason |
//! | `dd` | double-double arithmetic (about 106 bits) |
//! | `balance` | exact power-of-two prescaling and diagonal balancing |
//! | `condition` | singular to working precision?, checked inverse |
//! | `deflate` | the eigenvalue-0 part of a matrix split off (orthogonal stages, Sylvester) |
//! | `blocks` | block-triangular structure: diagonal blocks by strongly connected components |
//! | `hyman` | Hyman's characteristic function of a Hessenberg matrix, Newton refinement |
//! | `eigen` | eigenvalues: diagonal blocks, balancing, real Schur form, refinement, snapping to 0 |
//! | `expm` | matrix exponential (balanced scaling and squaring) and logarithm (inverse scaling and squaring) |
//! | `conjugate` | pairing of complex-conjugate roots (the one routine) |
//! | `roots` | polynomial roots: closed forms, companion eigenvalues, double-double Aberth |
//! | `wide` | roots over wide coefficient ranges: variable scaling, backward error, f64 Aberth |
//! | `phase` | continuous phase: unwrapping samples, phase from factors |
//! | `shape` | matrices read from data: the declared shape checked before building |
//! | `schur` | real Schur form with its orthogonal factor, complex (triangular) Schur form |
//! | `orthogonal` | full QR, orthonormal complements, singular values, numerical rank |
//! | `sign` | the matrix sign function (scaled Newton iteration) |

pub(crate) mod balance;
pub(crate) mod blocks;
pub(crate) mod condition;
pub(crate) mod conjugate;
pub(crate) mod dd;
pub(crate) mod deflate;
pub(crate) mod eigen;
pub(crate) mod expm;
pub(crate) mod hyman;
pub(crate) mod orthogonal;
pub(crate) mod phase;
pub(crate) mod roots;
pub(crate) mod schur;
pub(crate) mod shape;
pub(crate) mod sign;
pub(crate) mod tolerance;
pub(crate) mod wide;
