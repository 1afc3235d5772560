//! What the frequency-domain functions evaluate: the private form of a model ([`Model`]) and of
//! one of its channels ([`Channel`]), made from a [`TransferFunction`], a [`StateSpace`] or a
//! [`DelayedSystem`] by the sealed [`FreqModel`] behind
//! [`FrequencyDomain`](super::FrequencyDomain). The items are `pub` only so that the sealed
//! public trait may name them; this module is not reachable from outside the crate.
//!
//! Every function of [`freq`](super) evaluates a model at points `s` of the complex plane (on
//! the frequency axis `s = jω`, or next to it where a Nyquist contour is indented) through
//! [`Model::eval`] and [`Channel::eval`].
//!
//! **Discrete time.** A discrete-time model is evaluated at `z = e^{jωTs}` on the unit circle
//! ([`Model::response`]); its channels ([`Channel`]) are seen through the Cayley map
//! `z = (1 + s)/(1 − s)` of [`cayley`](super::cayley): [`Channel::eval`] at a point `s` of the
//! mapped plane evaluates the discrete model itself at `z = (1 + s)/(1 − s)`, and
//! [`Channel::rational`] is the mapped transfer function `G((1 + s)/(1 − s))`. So every
//! algorithm written for the frequency axis `s = jν` (crossings, continuous phase, the Nyquist
//! count) runs unchanged on a discrete channel; [`Channel::frequency`] takes its answers back
//! to `ω = 2 atan(ν)/Ts`, and [`Channel::own_rational`] is the channel in `z`.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::cayley;
use super::hessenberg::{Hessenberg, cdiv};
use crate::delay::DelayedSystem;
use crate::error::{Error, Result};
use crate::linalg::balance::balanced_similarity;
use crate::lti::TimeDomain;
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
            domain: self.domain(),
        })
    }
}

impl FreqModel for StateSpace {
    fn freq_model(&self) -> Result<Model> {
        let g = balanced(self)?;
        let h = Box::new(Hessenberg::of(&g));
        Ok(Model {
            domain: self.domain(),
            kind: Kind::Ss(g, h),
        })
    }
}

impl FreqModel for DelayedSystem {
    fn freq_model(&self) -> Result<Model> {
        if self.core().is_discrete() {
            // a discrete delay model has no delays (its delays would be z^-k): it is its core
            return self.core().freq_model();
        }
        let core = Hessenberg::of(&balanced(self.core())?);
        Ok(Model {
            kind: Kind::Delayed(Box::new(Delayed {
                sys: self.clone(),
                core,
            })),
            domain: TimeDomain::Continuous,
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
    Ok(StateSpace::new(a, b, c, g.d().clone())?.in_domain(g.domain()))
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
    domain: TimeDomain,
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

    /// The time domain of the model.
    pub fn domain(&self) -> TimeDomain {
        self.domain
    }

    /// The transfer matrix at the frequency `ω` (rad/s): `G(jω)`, in discrete time
    /// `G(e^{jωTs})`.
    pub fn response(&self, w: f64) -> DMatrix<Complex64> {
        self.eval(crate::ss::frequency_point(self.domain, w))
    }

    /// True when a pole (hidden modes included) is not stable: `Re p ≥ 0`, in discrete time
    /// `|p| ≥ 1 − 10⁻¹²` (a pole on the unit circle computed with rounding, see
    /// [`ON_UNIT_CIRCLE`]).
    ///
    /// # Errors
    /// As [`poles`](Self::poles).
    pub fn has_unstable_pole(&self) -> Result<bool> {
        let poles = self.poles()?;
        Ok(match self.domain {
            TimeDomain::Continuous => poles.iter().any(|p| p.re >= 0.0),
            TimeDomain::Discrete { .. } => poles.iter().any(|p| p.norm() >= 1.0 - ON_UNIT_CIRCLE),
        })
    }

    /// The transfer matrix at a complex `s` (outputs × inputs) — in discrete time at a complex
    /// `z`.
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
        let own = self.own_channel(output, input)?;
        match self.domain {
            TimeDomain::Continuous => Ok(own),
            TimeDomain::Discrete { ts } => Channel::sampled(own, ts),
        }
    }

    /// Channel `(output, input)` in the model's own variable (`s` or `z`).
    fn own_channel(&self, output: usize, input: usize) -> Result<Channel> {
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
    Sampled(Box<Sampled>),
}

/// A discrete-time channel seen through the Cayley map (see the [module docs](self)).
#[derive(Debug, Clone)]
struct Sampled {
    ts: f64,
    /// The channel in `z` (a `Tf` or `Ss` channel).
    own: Channel,
    /// `G((1 + s)/(1 − s))`.
    mapped: TransferFunction,
}

impl Channel {
    /// A discrete channel (`own`, in `z`, sample time `ts`) seen through the Cayley map.
    fn sampled(own: Channel, ts: f64) -> Result<Channel> {
        let g = own.rational().ok_or_else(|| Error::Invalid {
            what: "a discrete-time channel must be rational".into(),
        })?;
        let mapped = cayley::map_tf(g)?;
        Ok(Channel {
            kind: ChannelKind::Sampled(Box::new(Sampled { ts, own, mapped })),
        })
    }

    /// The sample time of a discrete channel; `None` in continuous time.
    pub fn sample_time(&self) -> Option<f64> {
        match &self.kind {
            ChannelKind::Sampled(d) => Some(d.ts),
            _ => None,
        }
    }

    /// The frequency `ω` (rad/s) of the point `jx` where [`at`](Self::at) evaluates: `x`
    /// itself in continuous time, `2 atan(x)/Ts` in discrete time (`π/Ts` for `x = ∞`).
    pub fn frequency(&self, x: f64) -> f64 {
        match &self.kind {
            ChannelKind::Sampled(d) => cayley::to_frequency(x, d.ts),
            _ => x,
        }
    }

    /// The point `x` of [`at`](Self::at) for the frequency `0 ≤ ω` (≤ `π/Ts` in discrete
    /// time): the inverse of [`frequency`](Self::frequency).
    pub fn working(&self, w: f64) -> f64 {
        match &self.kind {
            ChannelKind::Sampled(d) => cayley::to_nu(w, d.ts),
            _ => w,
        }
    }

    /// The response at the frequency `ω` (rad/s): `G(jω)`, in discrete time `G(e^{jωTs})`
    /// (for any ω, also beyond the Nyquist frequency).
    pub fn response(&self, w: f64) -> Complex64 {
        match &self.kind {
            ChannelKind::Sampled(d) => d.own.eval(Complex64::from_polar(1.0, w * d.ts)),
            _ => self.at(w),
        }
    }

    /// The rational channel in the model's own variable (`z` in discrete time, where
    /// [`rational`](Self::rational) is the mapped one); `None` with delays.
    pub fn own_rational(&self) -> Option<&TransferFunction> {
        match &self.kind {
            ChannelKind::Sampled(d) => d.own.rational(),
            _ => self.rational(),
        }
    }

    /// True for a discrete channel with a pole at `z = −1` (infinite gain at `π/Ts`; the
    /// mapped channel is improper).
    pub fn pole_at_nyquist(&self) -> bool {
        match &self.kind {
            ChannelKind::Sampled(d) => d
                .own
                .rational()
                .is_some_and(|g| cayley::pole_at_minus_one(g.den())),
            _ => false,
        }
    }

    /// A point `s` of the working plane where [`eval`](Self::eval) is evaluated, as a point of
    /// the model's own plane (`z = (1 + s)/(1 − s)` in discrete time).
    pub fn own_point(&self, s: Complex64) -> Complex64 {
        match &self.kind {
            ChannelKind::Sampled(_) => cayley::to_z(s),
            _ => s,
        }
    }

    /// `G(s)` at a complex `s` (infinite at a pole); for a discrete channel `G(z)` at
    /// `z = (1 + s)/(1 − s)`.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        match &self.kind {
            ChannelKind::Sampled(d) => {
                if s == Complex64::new(0.0, 0.0) && d.mapped.den().zeros_at_origin() > 0 {
                    // a pole at z = 1 (to rounding of the coefficients: see map_tf)
                    return Complex64::new(f64::INFINITY, 0.0);
                }
                d.own.eval(cayley::to_z(s))
            }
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
            ChannelKind::Sampled(d) => Some(&d.mapped),
        }
    }

    /// The channel with every delay set to zero (the rational channel itself when it has none):
    /// what the channel tends to as `ω → 0`.
    pub fn delay_free(&self) -> &TransferFunction {
        match &self.kind {
            ChannelKind::Tf(g) => g,
            ChannelKind::Ss { tf, .. } => tf,
            ChannelKind::Delayed { delay_free, .. } => delay_free,
            ChannelKind::Sampled(d) => &d.mapped,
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
    /// whose delays sit in no loop of their own; of a discrete channel, its poles in `z` mapped
    /// to the working plane by `s = (z − 1)/(z + 1)`.
    ///
    /// # Errors
    /// As [`TransferFunction::poles`] and [`StateSpace::poles`]; [`Error::Invalid`] for a delay
    /// model whose delays sit in a loop of the model itself (`det(I − P22 Δ)` is not 1: its
    /// poles are the roots of a quasi-polynomial, infinitely many), and for a discrete channel
    /// with a pole at `z = −1`.
    pub fn open_loop_poles(&self) -> Result<Vec<Complex64>> {
        match &self.kind {
            ChannelKind::Sampled(d) => {
                // the discrete poles mapped by s = (z − 1)/(z + 1): outside the unit circle is
                // the right half-plane
                if self.pole_at_nyquist() {
                    return Err(Error::Invalid {
                        what: "the open loop has a pole at z = −1 (infinite gain at the Nyquist                                frequency π/Ts): its Nyquist curve does not close"
                            .into(),
                    });
                }
                // the poles at z = 1 to rounding are integrators at s = 0 exactly (as many
                // as the mapped denominator has, see cayley::map_tf): the nearest ones
                let mut s: Vec<Complex64> = d
                    .own
                    .open_loop_poles()?
                    .into_iter()
                    .map(cayley::to_s)
                    .collect();
                s.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
                let k = d.mapped.den().zeros_at_origin();
                for p in s.iter_mut().take(k) {
                    *p = Complex64::new(0.0, 0.0);
                }
                Ok(s)
            }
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

/// A discrete pole with `|p| ≥ 1 − 10⁻¹²` is on (or outside) the unit circle: a pole on the
/// circle (`z = ±1`, a sampled oscillator) comes out of the eigenvalue routine within rounding
/// of it, `~1e-16`, on either side; a pole that close inside could not be told from one on the
/// circle by any evaluation.
pub(crate) const ON_UNIT_CIRCLE: f64 = 1e-12;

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
