//! The crate's tolerance policy: every threshold below which a number counts as zero, equal,
//! converged or whole, in one place, each with the reason for its value.
//!
//! Two kinds of tolerance appear. *Rounding-error bounds* scale with the machine epsilon `ε`,
//! the size of the problem and the size of the data (`16 n ε ‖A‖`): a result inside the bound
//! is indistinguishable from the exact value it is snapped to. *Decision tolerances* (pairing
//! roots, rounding a quotient to a whole number of steps) are fixed relative thresholds far
//! above rounding and far below any difference a user means.

// ---------------------------------------------------------------------------------------------
// rounding-error bounds

/// Safety factor `c` of the rounding-error bounds `c · n · ε · scale` of dense `O(n³)` matrix
/// computations (LU, QR, real Schur form, matrix products of length n).
///
/// Their backward error is a modest multiple of `n ε ‖A‖` (Higham, *Accuracy and Stability of
/// Numerical Algorithms*, ch. 9 and 19); 16 covers the constants of those bounds without
/// reaching values a model really has. Used for: the error radius of an eigenvalue (the
/// rounding bound of its characteristic function over the derivative, at least `16 n ε ‖B‖` of
/// a block reduced by orthogonal similarities) within which it is snapped to 0 (integrators
/// stay integrators), the smallest-to-largest pivot ratio below
/// which a matrix is singular to working precision, Markov parameters `c A^k b` below their
/// accumulated rounding error `16 (n + 1)(k + 1) ε |c| |A|^k |b|` (exactly zero), and the
/// singular-value ratio of a singular Newton Jacobian in the equilibrium search.
pub(crate) const ROUNDING_FACTOR: f64 = 16.0;

/// The rounding-error bound `16 n ε scale` (see [`ROUNDING_FACTOR`]).
pub(crate) fn rounding_bound(n: usize, scale: f64) -> f64 {
    ROUNDING_FACTOR * n as f64 * f64::EPSILON * scale
}

/// Deflation threshold of the real Schur iteration: a subdiagonal entry below `ε` times its
/// diagonal neighbours is zero (LAPACK's `hqr` criterion; anything larger costs accuracy,
/// anything smaller iterations that cannot improve on rounding).
pub(crate) const SCHUR_CONVERGENCE: f64 = f64::EPSILON;

/// Gram–Schmidt drops a vector whose component orthogonal to the basis so far is below `1e-12`
/// of its norm: it is dependent on the basis to within rounding of the (twice repeated)
/// projection, which leaves about `1e-15` relative, with three orders of magnitude of margin
/// for the accumulated rounding of the rows `c A^k` it is applied to.
pub(crate) const DEPENDENT_VECTOR: f64 = 1e-12;

/// Factor of the numerical-rank tolerance `max(r, c) ε σ_max` of an r×c matrix: a singular value
/// below it counts as zero. Factor 1 is numpy's `matrix_rank` and MATLAB's `rank` default — the
/// backward error of the SVD itself — so ranks agree with what users of those tools see.
pub(crate) const MATRIX_RANK: f64 = 1.0;

/// A matrix that must be symmetric (a weight, a covariance, the right-hand side of a Lyapunov
/// equation) is accepted when `max |Mᵢⱼ − Mⱼᵢ| ≤ 1e-10 max |Mᵢⱼ|`, and its symmetric part
/// `(M + Mᵀ)/2` is used: products such as `G Q Gᵀ` are symmetric only to rounding
/// (`1e-16` relative), while an asymmetry a user typed is far larger.
pub(crate) const SYMMETRY: f64 = 1e-10;

/// Rank decisions of the controllability / observability staircase (the Kalman decomposition
/// by orthogonal transformations): a singular value of a staircase block counts as zero when
/// it is at most `max(n², 16 n) ε ‖[A, B]‖_F`. `n² ε` is SLICOT's default (`TOLDEF` of
/// `tb01pd`, `ab01nd`, which python-control's `minreal` calls), `16 n ε` the crate's rounding
/// bound ([`ROUNDING_FACTOR`]) for small n: a coupling below it is indistinguishable from the
/// rounding of the interconnection that built the model.
pub(crate) fn staircase_tolerance(n: usize, norm: f64) -> f64 {
    let n = n as f64;
    (n * n).max(ROUNDING_FACTOR * n) * f64::EPSILON * norm
}

/// PBH test per mode: the mode λ is uncontrollable when `σ_min([λI − A, B]) ≤ 2⁻²⁶ ‖[A, B]‖_F`
/// (2⁻²⁶ = √ε). The test is evaluated at the *computed* eigenvalue, which is off by about
/// `ε ‖A‖` for a simple eigenvalue but by `√ε ‖A‖` for a double (defective) one; `√ε` accepts
/// both. It is a diagnostic per mode; the structural decisions (is the pair controllable,
/// stabilisable) use the staircase, whose transformations are exactly orthogonal.
pub(crate) const PBH_RANK: f64 = 1.4901161193847656e-8;

// ---------------------------------------------------------------------------------------------
// roots of polynomials

/// Backward error accepted of each computed root `r` of a degree-n polynomial, per degree:
/// `|p(r)| / Σ |c_k| |r|^k ≤ 16 (n + 1) ε` (the factor times `n + 1`). A backward-stable
/// method leaves a modest multiple of `n ε`; Newton polishing less. A root beyond it was lost
/// (a companion matrix's small roots next to a large one) and is found again by Aberth's
/// iteration; a root still beyond it is an error, not a value.
pub(crate) const ROOT_BACKWARD_ERROR: f64 = ROUNDING_FACTOR * f64::EPSILON;

/// A computed eigenvalue or root is refined (Newton steps on the characteristic function or the
/// polynomial) only when the first Newton step is below `1/100` of its distance to the nearest
/// other computed value: it is then isolated, a simple root whose error the step corrects. In a
/// cluster — a multiple root split by rounding, `m` values about `δ` apart around the true
/// root — the step is about `δ / m`, a quarter to a fifth of the gap for double and triple
/// roots: Newton would pull the cluster's members towards points that are no longer the roots
/// of any nearby polynomial (the characteristic polynomial rebuilt from a refined triple pole
/// of `(s + a)³` sampled at 0.1 s was off by 2e-7, from the Schur values by 1e-15), so the
/// backward-stable unrefined values are kept.
pub(crate) const REFINE_ISOLATION: f64 = 1e-2;

/// A refined eigenvalue or root that moved by less than its own error radius
/// (`c n ε Σ|c_k||z|^k / |p'(z)|`, the rounding bound of the evaluation over the derivative) is
/// reverted to the Schur value when that radius exceeds `1e-13` of its magnitude: the value is
/// then not determined to 13 digits by its polynomial (clustered roots of a badly conditioned
/// characteristic polynomial, six poles within 0.04 of z = 1: radius 1e-5), the move is noise,
/// and it costs the set of values its backward stability (the polynomial rebuilt from them was
/// off by 1e-6 relative, from the Schur values by 1e-14). A well-determined root (±2j of
/// `(s + 1)(s² + 4)`, radius 1e-14) keeps its polished value, which may be exact.
pub(crate) const REFINE_NOISE: f64 = 1e-13;

/// A root `r` with positive imaginary part and a root `l` with negative imaginary part are a
/// complex-conjugate pair when `|conj(l) − r| ≤ 1e-6 |r|`.
///
/// Computed conjugate roots of a real polynomial agree to rounding (`1e-15` relative) when they
/// are simple and to `√ε ≈ 1.5e-8` when they are double; `1e-6` accepts both with margin and
/// rejects roots the caller meant to be distinct.
pub(crate) const CONJUGATE_PAIRING: f64 = 1e-6;

/// A root given to [`Poly::from_roots`](crate::poly::Poly::from_roots) whose imaginary part is
/// within `1e-10` of the largest root's magnitude is real: its imaginary part is rounding noise
/// of the computation that produced it (eigenvalues of a real matrix are good to about
/// `1e-14` of ‖A‖), and treating it as real keeps the coefficients real.
pub(crate) const REAL_ROOT: f64 = 1e-10;

/// A root found by the double-double Aberth iteration whose imaginary part is within `1e-12` of
/// its own magnitude is real: the iteration resolves roots to a few ulp (`1e-15`), so a larger
/// imaginary part is a true complex root, a smaller one the residue of a real one.
pub(crate) const DD_REAL_ROOT: f64 = 1e-12;

/// The Aberth iteration stops when no root moves by more than `1e-17` of its magnitude: below
/// half an ulp (`ε / 2 ≈ 1.1e-16`), a correction no longer changes the `f64` root.
pub(crate) const ABERTH_CONVERGED: f64 = 1e-17;

/// The Aberth iteration's roots are accepted when the last correction of every root is below
/// `1e-9` of its magnitude. Up to order 25 it reaches [`ABERTH_CONVERGED`]; around order 30 the
/// double-double residual limits it to about `1e-10`, still accepted; beyond, the roots are
/// wrong in the leading digits and the answer is an error rather than a wrong value.
pub(crate) const ABERTH_ACCEPTED: f64 = 1e-9;

/// Two roots of the Aberth iteration closer than `1e-9` of their magnitude have collapsed onto
/// one (the simultaneous iteration failed); the roots of a Padé polynomial are simple and far
/// more separated than that.
pub(crate) const DISTINCT_ROOTS: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// matrix sign function and Riccati equations

/// The Newton sign iteration has converged when an update changes the iterate by less than
/// `1e-9` (relative, Frobenius) twice in a row: the iteration converges quadratically, so the
/// step after a change of `1e-9` changes it at the level of rounding (`1e-18` before rounding),
/// and the second test confirms it. The Riccati solvers refine the result by Newton's method
/// on the equation itself, so the sign need not be more accurate than that.
pub(crate) const SIGN_CONVERGED: f64 = 1e-9;

/// Determinantal scaling of the sign iteration is switched off once an update changes the
/// iterate by less than `1e-2`: near convergence the scale factor is 1 to first order and
/// scaling only disturbs the quadratic convergence (Higham, *Functions of Matrices*, §5.5).
pub(crate) const SIGN_SCALING_OFF: f64 = 1e-2;

/// Iteration budget of the sign iteration: with determinantal scaling it needs about 10
/// iterations for a Hamiltonian whose eigenvalues span 10 orders of magnitude, and an
/// eigenvalue close to the imaginary axis slows it down; 100 leaves room and bounds the work.
pub(crate) const SIGN_MAX_ITERATIONS: usize = 100;

/// Iteration budget of the structure-preserving doubling algorithm (discrete Riccati): its
/// error falls like `ρ^(2^k)`, `ρ < 1` the ratio of the stable to the unstable eigenvalues of
/// the symplectic pencil, so 60 doublings suffice unless `ρ` is within about `1e-17` of 1 —
/// a mode on the unit circle, where no stabilising solution exists.
pub(crate) const DOUBLING_MAX_ITERATIONS: usize = 60;

/// Newton refinement steps after the sign or doubling iteration: each squares the relative
/// error, so two reach rounding from the `1e-9` of [`SIGN_CONVERGED`]; the refinement stops
/// earlier when a correction no longer shrinks.
pub(crate) const RICCATI_NEWTON_STEPS: usize = 8;

/// A Riccati solution is accepted when its relative residual
/// `‖R(X)‖_F / (‖Q‖_F + 2 ‖A‖_F ‖X‖_F + ‖G‖_F ‖X‖²_F)` is at most `1e-10`: a backward-stable
/// solution has a residual of a few `ε`, and a problem whose residual cannot be brought below
/// `1e-10` is too close to having no stabilising solution to trust the answer.
pub(crate) const RICCATI_RESIDUAL: f64 = 1e-10;

/// The stable/unstable split of a model (balanced reduction of unstable models) is accepted
/// when, in the orthogonal basis of the stable invariant subspace from the matrix sign, the
/// block below the stable one is at most `1e-10 ‖A‖_F`; it is then set to zero. Computed to
/// rounding it is `ε ‖A‖` times the conditioning of the subspace; zeroing a block of
/// `1e-10 ‖A‖` changes the model by less than the balanced reduction's accuracy targets.
pub(crate) const SPECTRAL_SPLIT: f64 = 1e-10;

// ---------------------------------------------------------------------------------------------
// pole-zero cancellation

/// A zero z of a transfer function cancels a pole within `1000 √ε |z|` of it (python-control's
/// default for `minreal`, from Octave's): computed roots of a product of polynomials are good to
/// about `ε` relative when simple and to `√ε` when double, so a pair that should cancel is
/// found even at a double root, while distinct roots a user means are far further apart than
/// `1.5e-5` relative. The value is `1000 · 2⁻²⁶`.
pub(crate) const TF_CANCELLATION: f64 = 1000.0 * 1.4901161193847656e-8;

/// The absolute floor `1000 ε` of [`TF_CANCELLATION`] for roots at or near the origin.
pub(crate) const TF_CANCELLATION_FLOOR: f64 = 1000.0 * f64::EPSILON;

// ---------------------------------------------------------------------------------------------
// time grids

/// A run of length `T` with step `h` takes `T / h` steps when that quotient is within `1e-12`
/// (relative) of an integer, else `ceil(T / h)`: `1.1 / 0.1 = 11.000000000000002` is 11 steps,
/// not 12. A quotient of two rounded decimals is off its integer by a few ulp (`1e-15`); a run
/// whose step is meant to be shorter than `T / k` by less than `1e-12` does not exist.
pub(crate) const GRID_STEP_ROUNDING: f64 = 1e-12;

/// A delay within `1e-9` steps of a whole number `J` of steps is taken as exactly `J` steps, and
/// read at the grid's nodes (bit for bit) rather than interpolated: the change of the delay by
/// at most `1e-9 h` is far below the interpolation error `O(h⁴)` it avoids, and the rounding of
/// `Td / h` from decimal inputs is far below `1e-9`.
pub(crate) const DELAY_STEP_ROUNDING: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// the step-size check of RK4 runs

/// A mode whose real part is positive but within `1e-12` of its magnitude is marginal, not
/// growing: the eigenvalues of a matrix with modes on the imaginary axis come out with real
/// parts of rounding size (`1e-16 |λ|`), and `1e-12` keeps a margin of four orders over that
/// while no growth a user means (a time constant 10¹² times the period) is that small.
pub(crate) const MARGINAL_MODE: f64 = 1e-12;

/// A step is refused when it makes a decaying or marginal mode grow by more than `1e-12` per
/// step: `|R(hλ)|` of a marginal mode at a stable step is 1 to rounding (`1e-16`), and a
/// growth of `1e-12` per step takes 10⁹ steps (the longest run allowed) to reach 0.1 %.
pub(crate) const STEP_GROWTH: f64 = 1e-12;

// ---------------------------------------------------------------------------------------------
// Newton iterations (equilibrium search)

/// Default residual tolerance of the Newton equilibrium search: `max_i |f_i| ≤ 1e-12`, about
/// 10⁴ ε for state derivatives of order 1 — reached in a step or two of quadratic convergence,
/// after which extra correction steps polish the result to rounding anyway.
pub(crate) const NEWTON_TOLERANCE: f64 = 1e-12;

/// A point the Newton equilibrium search ends at is an equilibrium only if the next Newton
/// step is below `1e-6` of the unknowns' scale `max(1, max_k |z_k|)`: at a root of `f` with a
/// regular Jacobian the step after convergence is rounding (`1e-16` relative), and still below
/// `1e-6` for a Jacobian conditioned up to 1e10; where `f` only tends to 0 at infinity
/// (`x' = 1/x`: the step doubles x, its residual 2e-13 at x = 4.4e12 passed the tolerance) the
/// step is as large as the unknowns themselves.
pub(crate) const EQUILIBRIUM_STEP: f64 = 1e-6;

/// Sufficient-decrease constant `c` of the damped Newton step (Armijo): the step `α` is taken
/// when `‖f(z + α dz)‖ ≤ (1 − c α) ‖f(z)‖`; `1e-4` is the customary value (Nocedal & Wright,
/// *Numerical Optimization*, §3.1): almost any decrease counts.
pub(crate) const ARMIJO_DECREASE: f64 = 1e-4;

/// The damped Newton step gives up when the step length `α` has been halved below `1e-10`
/// (about 33 halvings) without a decrease: the Newton direction is then no descent direction
/// at rounding level either.
pub(crate) const MIN_NEWTON_DAMPING: f64 = 1e-10;

// ---------------------------------------------------------------------------------------------
// sampled time

/// Two sample times within `1e-12` (relative) of each other are the same: `3 × 0.1` and `0.3`
/// differ by one ulp (`1e-16`), models sampled at rates a user means to be different differ by
/// far more than `1e-12`.
pub(crate) const SAMPLE_TIME_MATCH: f64 = 1e-12;

/// The matrix logarithm takes square roots until `‖M − I‖₁ ≤ 1/4`, where the `[8/8]` Padé
/// approximant of `log(I + X)` is exact to the unit roundoff (Higham, *Functions of Matrices*,
/// Table 11.1: θ₈ = 0.34; 1/4 leaves a margin for the norm bound's slack).
pub(crate) const LOG_SERIES_RADIUS: f64 = 0.25;

/// The Denman–Beavers square-root iteration converges quadratically: once `‖M_k − I‖₁` is
/// below `1e-10`, the next iterate is at rounding level (`1e-20` before rounding), so it takes
/// one more step and stops.
pub(crate) const SQRT_CONVERGED: f64 = 1e-10;
