//! Interconnection of LTI models in state space: blocks stacked block-diagonally and wired by
//! one static map — the one routine behind [`connect`](crate::connect) and the interconnections
//! of the delay model ([`DelayedSystem`](crate::delay::DelayedSystem)).
//!
//! Stack the blocks (`A_d, B_d, C_d, D_d`; states block after block) and write the wiring as
//! `u = M y + N w` (block inputs `u` from block outputs `y` and external inputs `w`), the
//! chosen outputs as `z = S_y y + S_w w`. With `y = C_d x + D_d u`:
//! `(I − D_d M) y = C_d x + D_d N w`, solved once with `F = (I − D_d M)⁻¹` (an algebraic loop
//! of direct feedthroughs has a unique solution exactly when that matrix is regular):
//!
//! `A = A_d + B_d M F C_d`, `B = B_d (M F D_d N + N)`, `C = S_y F C_d`,
//! `D = S_y F D_d N + S_w`.

use nalgebra::DMatrix;

use crate::error::{Error, Result};
use crate::linalg::condition::invert_checked;
use crate::lti::{Operand, TimeDomain, joint_domain};
use crate::ss::StateSpace;

/// The time domain all `blocks` share (a static gain joins any), `name(k)` naming block `k`
/// in the error.
///
/// # Errors
/// [`Error::TimeDomainMismatch`] naming the first block with dynamics and the first block of
/// another domain.
pub(crate) fn common_domain(
    blocks: &[&StateSpace],
    name: impl Fn(usize) -> String,
) -> Result<TimeDomain> {
    let mut acc = Operand {
        domain: TimeDomain::Continuous,
        is_static: true,
    };
    let mut decider = None;
    for (k, b) in blocks.iter().enumerate() {
        let op = b.operand();
        let what = match decider {
            Some(first) => format!("{} and {}", name(first), name(k)),
            None => name(k),
        };
        acc = Operand {
            domain: joint_domain(&what, acc, op)?,
            is_static: acc.is_static && op.is_static,
        };
        if decider.is_none() && !op.is_static {
            decider = Some(k);
        }
    }
    Ok(acc.domain)
}

/// The blocks stacked block-diagonally: states, inputs and outputs block after block, in
/// their common time domain.
///
/// # Errors
/// [`Error::TimeDomainMismatch`] if two blocks with dynamics are of different domains.
pub(crate) fn append(blocks: &[&StateSpace]) -> Result<StateSpace> {
    let domain = common_domain(blocks, |k| format!("interconnection: block {k}"))?;
    let n: usize = blocks.iter().map(|b| b.n_states()).sum();
    let m: usize = blocks.iter().map(|b| b.n_inputs()).sum();
    let p: usize = blocks.iter().map(|b| b.n_outputs()).sum();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, m);
    let mut c = DMatrix::<f64>::zeros(p, n);
    let mut d = DMatrix::<f64>::zeros(p, m);
    let (mut xo, mut uo, mut yo) = (0, 0, 0);
    for s in blocks {
        let (nx, nu, ny) = (s.n_states(), s.n_inputs(), s.n_outputs());
        a.view_mut((xo, xo), (nx, nx)).copy_from(s.a());
        b.view_mut((xo, uo), (nx, nu)).copy_from(s.b());
        c.view_mut((yo, xo), (ny, nx)).copy_from(s.c());
        d.view_mut((yo, uo), (ny, nu)).copy_from(s.d());
        xo += nx;
        uo += nu;
        yo += ny;
    }
    Ok(StateSpace::new(a, b, c, d)?.in_domain(domain))
}

/// The wiring of a stacked system: `u = M y + N w`, outputs `S_y y + S_w w` (see the
/// [module docs](self)).
pub(crate) struct Wiring {
    /// block inputs × block outputs
    pub m: DMatrix<f64>,
    /// block inputs × external inputs
    pub n: DMatrix<f64>,
    /// chosen outputs × block outputs
    pub sy: DMatrix<f64>,
    /// chosen outputs × external inputs
    pub sw: DMatrix<f64>,
}

impl Wiring {
    /// No connections yet, for a stacked system with `mb` inputs and `pb` outputs, `me`
    /// external inputs and `po` chosen outputs.
    pub fn zeros(mb: usize, pb: usize, me: usize, po: usize) -> Wiring {
        Wiring {
            m: DMatrix::zeros(mb, pb),
            n: DMatrix::zeros(mb, me),
            sy: DMatrix::zeros(po, pb),
            sw: DMatrix::zeros(po, me),
        }
    }
}

/// The interconnected model of the stacked system `stacked` wired by `w`.
///
/// # Errors
/// [`Error::AlgebraicLoop`] (with `describe_loop(D_d M)` as its text) if `I − D_d M` is
/// singular.
pub(crate) fn close(
    stacked: &StateSpace,
    w: &Wiring,
    describe_loop: impl FnOnce(&DMatrix<f64>) -> String,
) -> Result<StateSpace> {
    let (ad, bd, cd, dd) = (stacked.a(), stacked.b(), stacked.c(), stacked.d());
    let pb = stacked.n_outputs();
    let dm = dd * &w.m;
    let e = DMatrix::<f64>::identity(pb, pb) - &dm;
    let f = invert_checked(e).ok_or_else(|| Error::AlgebraicLoop {
        what: describe_loop(&dm),
    })?;
    let fc = &f * cd;
    let fdn = &f * dd * &w.n;
    let a = ad + bd * &w.m * &fc;
    let b = bd * (&w.m * &fdn + &w.n);
    let c = &w.sy * &fc;
    let d = &w.sy * &fdn + &w.sw;
    Ok(StateSpace::new(a, b, c, d)?.in_domain(stacked.domain()))
}
