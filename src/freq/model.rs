//! What the frequency-domain functions evaluate: the private form of a model ([`Model`]) and of
//! one of its channels ([`Channel`]), made from a [`TransferFunction`], a [`StateSpace`] or a
//! [`DelayedSystem`] by the sealed [`FreqModel`] behind
//! [`FrequencyDomain`](super::FrequencyDomain). The items are `pub` only so that the sealed
//! public trait may name them; this module is not reachable from outside the crate.
//!
//! Every function of [`freq`](super) evaluates a model at points `s` of the complex plane (on
//! the frequency axis `s = jω`, or next to it where a Nyquist contour is indented) through
//! [`Model::eval`] and [`Channel::eval`]; a discrete-time model plugs in here, by evaluating at
//! `z = e^{jωTs}` instead.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::hessenberg::{Hessenberg, cdiv};
use crate::delay::DelayedSystem;
use crate::error::{Error, Result};
use crate::linalg::balance::balanced_similarity;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// The sealed conversion behind [`FrequencyDomain`](super::FrequencyDomain).
pub trait FreqModel {
    /// The model in the form the frequency-domain functions evaluate.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a transfer function with non-finite coefficients.
    fn freq_model(&self) -> Result<Model>;
}

impl FreqModel for TransferFunction {
    fn freq_model(&self) -> Result<Model> {
        self.check()?;
        Ok(Model {
            kind: Kind::Tf(self.clone()),
        })
    }
}

impl FreqModel for StateSpace {
    fn freq_model(&self) -> Result<Model> {
        let g = balanced(self)?;
        let h = Box::new(Hessenberg::of(&g));
        Ok(Model {
            kind: Kind::Ss(g, h),
        })
    }
}

impl FreqModel for DelayedSystem {
    fn freq_model(&self) -> Result<Model> {
        let core = Hessenberg::of(&balanced(self.core())?);
        Ok(Model {
            kind: Kind::Delayed(Box::new(Delayed {
                sys: self.clone(),
                core,
            })),
        })
    }
}

/// A delay model with its core ready for evaluation.
#[derive(Debug, Clone)]
struct Delayed {
    sys: DelayedSystem,
    core: Hessenberg,
}

impl Delayed {
    /// The transfer matrix with the exact delays, `P11 + P12 Δ (I − P22 Δ)⁻¹ P21`,
    /// `Δ = diag(e^{−τ_i s})` (as [`DelayedSystem::eval`], on the Hessenberg core).
    fn eval(&self, s: Complex64) -> DMatrix<Complex64> {
        let sys = &self.sys;
        let (m, p, q) = (sys.n_inputs(), sys.n_outputs(), sys.n_delays());
        let g = self.core.eval(s);
        let p11 = g.view((0, 0), (p, m)).into_owned();
        if q == 0 {
            return p11;
        }
        let delta: Vec<Complex64> = sys.delays().iter().map(|t| (-s * *t).exp()).collect();
        let p12d = DMatrix::from_fn(p, q, |i, j| g[(i, m + j)] * delta[j]);
        let p22d = DMatrix::from_fn(q, q, |i, j| g[(p + i, m + j)] * delta[j]);
        let p21 = g.view((p, 0), (q, m)).into_owned();
        let e = DMatrix::<Complex64>::identity(q, q) - p22d;
        match e.lu().solve(&p21) {
            Some(x) if x.iter().all(|v| v.is_finite()) => p11 + p12d * x,
            _ => DMatrix::from_element(p, m, Complex64::new(f64::INFINITY, 0.0)),
        }
    }
}

/// The same realisation after the diagonal power-of-two balancing of A (the same transfer
/// function, evaluated without losing digits to bad scaling).
fn balanced(g: &StateSpace) -> Result<StateSpace> {
    let (a, t) = balanced_similarity(g.a());
    let mut b = g.b().clone();
    let mut c = g.c().clone();
    for i in 0..g.n_states() {
        b.row_mut(i).unscale_mut(t[i]);
        c.column_mut(i).scale_mut(t[i]);
    }
    StateSpace::new(a, b, c, g.d().clone())
}

/// `G(s)` of a transfer function, infinite (not NaN) at a pole.
fn tf_eval(g: &TransferFunction, s: Complex64) -> Complex64 {
    let d = g.den().eval_complex(s);
    if d.norm() == 0.0 {
        return Complex64::new(f64::INFINITY, 0.0);
    }
    cdiv(g.num().eval_complex(s), d)
}

/// A model as the frequency-domain functions see it.
#[derive(Debug, Clone)]
pub struct Model {
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Tf(TransferFunction),
    Ss(StateSpace, Box<Hessenberg>),
    Delayed(Box<Delayed>),
}

impl Model {
    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        match &self.kind {
            Kind::Tf(_) => 1,
            Kind::Ss(g, _) => g.n_outputs(),
            Kind::Delayed(g) => g.sys.n_outputs(),
        }
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        match &self.kind {
            Kind::Tf(_) => 1,
            Kind::Ss(g, _) => g.n_inputs(),
            Kind::Delayed(g) => g.sys.n_inputs(),
        }
    }

    /// The transfer matrix at a complex `s` (outputs × inputs).
    pub fn eval(&self, s: Complex64) -> DMatrix<Complex64> {
        match &self.kind {
            Kind::Tf(g) => DMatrix::from_element(1, 1, tf_eval(g, s)),
            Kind::Ss(_, h) => h.eval(s),
            Kind::Delayed(g) => g.eval(s),
        }
    }

    /// The realisation of a rational model (a proper transfer function realised, balanced);
    /// `None` for a model with delays.
    ///
    /// # Errors
    /// [`Error::Improper`] for an improper transfer function.
    pub fn state_space(&self) -> Result<Option<StateSpace>> {
        match &self.kind {
            Kind::Tf(g) => Ok(Some(balanced(&g.to_state_space()?)?)),
            Kind::Ss(g, _) => Ok(Some(g.clone())),
            Kind::Delayed(_) => Ok(None),
        }
    }

    /// The poles: of the denominator (transfer function), eigenvalues of A (state space, hidden
    /// modes included), of the core (delay model: its poles when the delays sit in no loop).
    ///
    /// # Errors
    /// As [`TransferFunction::poles`] and [`StateSpace::poles`].
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        match &self.kind {
            Kind::Tf(g) => g.poles(),
            Kind::Ss(g, _) => g.poles(),
            Kind::Delayed(g) => g.sys.core().poles(),
        }
    }

    /// The sum of the model's delays (0 for a rational model): a bound on how fast the delays
    /// turn the phase, `|d arg / dω| ≤ Σ τ_i` for a delay in series.
    pub fn total_delay(&self) -> f64 {
        match &self.kind {
            Kind::Delayed(g) => g.sys.delays().iter().sum(),
            _ => 0.0,
        }
    }

    /// Channel `(output, input)` as a SISO model.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad index; as
    /// [`StateSpace::transfer_function`] and [`DelayedSystem::pade`] for the channel's
    /// (delay-free) transfer function.
    pub fn channel(&self, output: usize, input: usize) -> Result<Channel> {
        crate::error::check_index("output", output, self.n_outputs())?;
        crate::error::check_index("input", input, self.n_inputs())?;
        let kind = match &self.kind {
            Kind::Tf(g) => ChannelKind::Tf(g.clone()),
            Kind::Ss(g, _) => {
                let ss = g.select_outputs(&[output])?.select_inputs(&[input])?;
                let tf = ss.transfer_function(0, 0)?;
                let hess = Box::new(Hessenberg::of(&ss));
                ChannelKind::Ss { ss, hess, tf }
            }
            Kind::Delayed(g) => {
                let delay_free = g.sys.pade(0)?.transfer_function(output, input)?;
                ChannelKind::Delayed {
                    sys: g.clone(),
                    output,
                    input,
                    delay_free,
                }
            }
        };
        Ok(Channel { kind })
    }

    /// The only channel of a SISO model.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] naming `what` if the model is not SISO; as
    /// [`channel`](Self::channel).
    pub fn siso(&self, what: &str) -> Result<Channel> {
        let (p, m) = (self.n_outputs(), self.n_inputs());
        if (p, m) != (1, 1) {
            return Err(Error::DimensionMismatch {
                what: format!(
                    "{what} needs a single-input single-output model (outputs, inputs); pick a \
                     channel with select_outputs / select_inputs"
                ),
                expected: (1, 1),
                found: (p, m),
            });
        }
        self.channel(0, 0)
    }
}

/// One channel (a SISO model) as the frequency-domain functions see it.
#[derive(Debug, Clone)]
pub struct Channel {
    kind: ChannelKind,
}

#[derive(Debug, Clone)]
enum ChannelKind {
    Tf(TransferFunction),
    Ss {
        ss: StateSpace,
        hess: Box<Hessenberg>,
        tf: TransferFunction,
    },
    Delayed {
        sys: Box<Delayed>,
        output: usize,
        input: usize,
        delay_free: TransferFunction,
    },
}

impl Channel {
    /// `G(s)` at a complex `s` (infinite at a pole).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        match &self.kind {
            ChannelKind::Tf(g) => tf_eval(g, s),
            ChannelKind::Ss { hess, .. } => hess.eval(s)[(0, 0)],
            ChannelKind::Delayed {
                sys, output, input, ..
            } => sys.eval(s)[(*output, *input)],
        }
    }

    /// `G(jω)`.
    pub fn at(&self, w: f64) -> Complex64 {
        self.eval(Complex64::new(0.0, w))
    }

    /// The channel's transfer function when it is rational; `None` when it has delays.
    pub fn rational(&self) -> Option<&TransferFunction> {
        match &self.kind {
            ChannelKind::Tf(g) => Some(g),
            ChannelKind::Ss { tf, .. } => Some(tf),
            ChannelKind::Delayed { .. } => None,
        }
    }

    /// The channel with every delay set to zero (the rational channel itself when it has none):
    /// what the channel tends to as `ω → 0`.
    pub fn delay_free(&self) -> &TransferFunction {
        match &self.kind {
            ChannelKind::Tf(g) => g,
            ChannelKind::Ss { tf, .. } => tf,
            ChannelKind::Delayed { delay_free, .. } => delay_free,
        }
    }

    /// The sum of the model's delays (0 for a rational channel).
    pub fn total_delay(&self) -> f64 {
        match &self.kind {
            ChannelKind::Delayed { sys, .. } => sys.sys.delays().iter().sum(),
            _ => 0.0,
        }
    }

    /// The poles of the open loop the Nyquist criterion counts: the denominator's roots of a
    /// transfer function, the eigenvalues of A of a state-space model (hidden modes included:
    /// the criterion then counts them on both sides), the core's eigenvalues of a delay model
    /// whose delays sit in no loop of their own.
    ///
    /// # Errors
    /// As [`TransferFunction::poles`] and [`StateSpace::poles`]; [`Error::Invalid`] for a delay
    /// model whose delays sit in a loop of the model itself (`det(I − P22 Δ)` is not 1: its
    /// poles are the roots of a quasi-polynomial, infinitely many).
    pub fn open_loop_poles(&self) -> Result<Vec<Complex64>> {
        match &self.kind {
            ChannelKind::Tf(g) => g.poles(),
            ChannelKind::Ss { ss, .. } => ss.poles(),
            ChannelKind::Delayed { sys, .. } => {
                let sys = &sys.sys;
                if !delays_in_no_loop(sys) {
                    return Err(Error::Invalid {
                        what: "the open loop has delays inside loops of its own (det(I − P22 Δ) \
                               is not 1): its unstable poles, roots of a quasi-polynomial, are \
                               not counted; give the loop as a rational part with delays in \
                               series"
                            .into(),
                    });
                }
                sys.core().poles()
            }
        }
    }
}

/// Relative tolerance of `|det(I − P22(s) Δ(s)) − 1|` below which the delays of a delay model
/// sit in no loop of their own: the determinant is then exactly 1 (`P22 Δ` nilpotent), and its
/// computed value is 1 to rounding (`1e-15`); `1e-9` leaves a margin for the LU of a few
/// delay channels and rejects any real loop through a delay.
const NILPOTENT_LOOP: f64 = 1e-9;

/// True when `det(I − P22(jω) Δ(jω)) = 1` at three frequencies (a loop through the delays
/// would make it a non-constant function of ω; on the axis `|e^{−jωτ}| = 1` for every delay, so
/// no loop gain is hidden by a decaying exponential).
fn delays_in_no_loop(sys: &DelayedSystem) -> bool {
    let (m, p, q) = (sys.n_inputs(), sys.n_outputs(), sys.n_delays());
    if q == 0 {
        return true;
    }
    let core = sys.core();
    let shortest = sys
        .delays()
        .iter()
        .copied()
        .filter(|t| *t > 0.0)
        .fold(f64::INFINITY, f64::min);
    let scale = core.a().norm().max(1.0 / shortest).max(1.0);
    [
        0.618_033_988_7,
        std::f64::consts::SQRT_2,
        std::f64::consts::E,
    ]
    .iter()
    .all(|&x| {
        let s = Complex64::new(0.0, x * scale);
        let g = core.eval(s);
        let e = DMatrix::from_fn(q, q, |i, j| {
            let delta = (-s * sys.delays()[j]).exp();
            let id = if i == j { 1.0 } else { 0.0 };
            Complex64::new(id, 0.0) - g[(p + i, m + j)] * delta
        });
        let det = e.determinant();
        (det - 1.0).norm() <= NILPOTENT_LOOP
    })
}
