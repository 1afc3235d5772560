//! Sampled time: continuous models brought to discrete time (`c2d`) and back (`d2c`), and the
//! exact discrete delay `z^{-k}`.
//!
//! A model knows its [`TimeDomain`]: [`StateSpace`] and [`TransferFunction`] are continuous
//! (`s`) or discrete (`z`, sample time Ts), one type each. Sampling a continuous model gives a
//! model of the same type in `z`:
//!
//! ```
//! use dynsys::prelude::*;
//! let motor = dynsys::models::dc_motor::DcMotor::default().voltage_to_speed();
//! let sampled = motor.c2d(1e-3, C2d::Zoh)?;                 // 1 kHz, zero-order hold
//! assert_eq!(sampled.sample_time(), Some(1e-3));
//! let g0 = motor.dc_gain()?[(0, 0)];
//! assert!((sampled.dc_gain()?[(0, 0)] - g0).abs() < 1e-9 * g0);   // the hold keeps the dc gain
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! | method | [`C2d`] | sampled model | python-control / MATLAB |
//! |---|---|---|---|
//! | zero-order hold | `Zoh` | `Φ = e^{A Ts}`, `Γ = ∫₀^Ts e^{A s} ds B` (exact for inputs held over each sample) | `zoh` |
//! | first-order (triangle) hold | `Foh` | exact for inputs linear between samples (non-causal hold) | `foh` |
//! | Tustin / bilinear | `Tustin` | `s = (2/Ts)(z − 1)/(z + 1)` | `tustin`, `bilinear` |
//! | Tustin with prewarping | `TustinPrewarp { omega }` | the same with `Ts` replaced by `2 tan(ω Ts / 2) / ω`: exact at ω | `prewarp_frequency` |
//! | matched pole-zero | `Matched` | poles and zeros mapped by `z = e^{s Ts}`, low-frequency gain kept | `matched` |
//! | impulse invariance | `Impulse` | samples of the impulse response, `Ts h(k Ts)` | `impulse` |
//! | forward Euler | `ForwardEuler` | `s = (z − 1) / Ts` | `euler` |
//! | backward Euler | `BackwardEuler` | `s = (z − 1) / (z Ts)` | `backward_diff` |
//! | generalised bilinear | `Gbt { alpha }` | `s = (z − 1) / (Ts (α z + 1 − α))` | `gbt` |
//!
//! The state-space formulas are scipy's `cont2discrete` (which python-control's `sample`
//! calls), so a sampled model is the same realisation as python-control's, and transfer
//! functions are sampled through their state-space realisation (the same transfer function).
//! [`D2c`] inverts the zero-order hold (matrix logarithm) and Tustin (with or without
//! prewarping).
//!
//! **Matrix functions.** `e^{A Ts}` and the block-triangular forms of the holds
//! (`[[A, B], [0, 0]] Ts`, and `[[A, B, 0], [0, 0, I], [0, 0, 0]] Ts` for the first-order hold) are
//! nalgebra's scaling-and-squaring Padé exponential (Al-Mohy & Higham 2009, scipy's algorithm)
//! on a power-of-two balanced similar matrix; the logarithm of `d2c` is inverse scaling and
//! squaring with Denman–Beavers square roots and an `[8/8]` Padé approximant. Against
//! python-control 0.10.2 / scipy 1.17 on the 36 systems of `tests/data/discrete.json`
//! (integrators, complex pairs, MIMO, badly scaled): every sampled matrix within 1e-12
//! normwise relative (`tests/discrete/reference.rs` prints the measured maxima).
//!
//! **Bad input** is an `Err`: a sample time that is not finite and positive, a prewarp
//! frequency at or above the Nyquist frequency `π / Ts`, a discrete model given to `c2d` (or a
//! continuous one to `d2c`), `d2c` by zero-order hold of a model with a pole at `z = 0` or on
//! the negative real axis (no real logarithm: no continuous model samples to it), Tustin's
//! `d2c` of a pole at `z = −1`, impulse invariance of a model with a direct feedthrough, the
//! matched mapping of a MIMO model.

mod c2d;
mod d2c;

use nalgebra::DMatrix;

use crate::error::{Result, check_positive};
use crate::lti::TimeDomain;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

pub(crate) use c2d::{foh_blocks, zoh_blocks};

/// How [`c2d`](StateSpace::c2d) samples a continuous model (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum C2d {
    /// Zero-order hold: the input held constant over each sample (`zoh`).
    Zoh,
    /// First-order (triangle) hold: the input linear between samples (`foh`).
    Foh,
    /// Tustin's bilinear transform `s = (2/Ts)(z − 1)/(z + 1)` (`tustin`, `bilinear`).
    Tustin,
    /// Tustin with the frequency `omega` (rad/s, below the Nyquist frequency `π / Ts`)
    /// prewarped: continuous and sampled responses agree exactly there.
    TustinPrewarp {
        /// The frequency kept exact (rad/s).
        omega: f64,
    },
    /// Matched pole-zero mapping `z = e^{s Ts}` (SISO); the gain matched at low frequency.
    Matched,
    /// Impulse invariance: the sampled impulse response is `Ts` times the continuous one's
    /// samples (strictly proper models).
    Impulse,
    /// Forward Euler `s = (z − 1) / Ts` (`euler`).
    ForwardEuler,
    /// Backward Euler `s = (z − 1) / (z Ts)` (`backward_diff`).
    BackwardEuler,
    /// Generalised bilinear transform with weight `alpha` in [0, 1] (0 forward Euler, 1/2
    /// Tustin, 1 backward Euler; `gbt`).
    Gbt {
        /// The weight α in [0, 1].
        alpha: f64,
    },
}

/// How [`d2c`](StateSpace::d2c) brings a discrete model back to continuous time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum D2c {
    /// The continuous model whose zero-order-hold sampling is the given one (matrix
    /// logarithm): the inverse of [`C2d::Zoh`] for models sampled faster than twice their
    /// fastest oscillation (`|Im s| Ts < π`).
    Zoh,
    /// The inverse of Tustin's transform ([`C2d::Tustin`]).
    Tustin,
    /// The inverse of [`C2d::TustinPrewarp`] with the same `omega`.
    TustinPrewarp {
        /// The prewarped frequency (rad/s).
        omega: f64,
    },
}

impl StateSpace {
    /// The delay of `k` samples `y[n] = u[n − k]` on each of `channels` signals, exactly
    /// (`z^{-k}` per channel, `k · channels` states: a shift register), sample time `ts`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) unless `ts` is finite and
    /// positive.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let d = StateSpace::delay_samples(2, 1, 0.1)?;
    /// assert_eq!(d.n_states(), 2);
    /// assert!(d.transfer_function(0, 0)?.approx_eq(&TransferFunction::delay_samples(2, 0.1)?, 1e-15));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn delay_samples(k: usize, channels: usize, ts: f64) -> Result<StateSpace> {
        let domain = TimeDomain::discrete(ts)?;
        let (n, m) = (k * channels, channels);
        if k == 0 {
            return Ok(StateSpace::from_gain(DMatrix::identity(m, m))?.in_domain(domain));
        }
        // per channel c: states x_{c,1} … x_{c,k}, x_{c,1}[n+1] = u_c[n],
        // x_{c,i+1}[n+1] = x_{c,i}[n], y_c = x_{c,k}
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, m);
        let mut c = DMatrix::zeros(m, n);
        for ch in 0..channels {
            let o = ch * k;
            b[(o, ch)] = 1.0;
            for i in 1..k {
                a[(o + i, o + i - 1)] = 1.0;
            }
            c[(ch, o + k - 1)] = 1.0;
        }
        StateSpace::new_discrete(a, b, c, DMatrix::zeros(m, m), ts)
    }
}

impl TransferFunction {
    /// The transfer function sampled with sample time `ts` by `method` (see the
    /// [module docs](crate::discrete)): through the state-space realisation for the holds and
    /// impulse invariance, by substituting `s = (z − 1) / (Ts (α z + 1 − α))` into the
    /// coefficients for the bilinear family (Tustin, prewarped Tustin, Euler, `Gbt`), from the
    /// poles and zeros for [`C2d::Matched`].
    ///
    /// # Errors
    /// As [`StateSpace::c2d`]; [`Error::Improper`](crate::Error::Improper) for an improper
    /// transfer function sampled by a hold or impulse invariance (the bilinear family and the
    /// matched mapping map improper ones too).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // 1 / (s + 1) at Ts = 0.1 s, zero-order hold: (1 − e^{−0.1}) / (z − e^{−0.1})
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.c2d(0.1, C2d::Zoh)?;
    /// let p = (-0.1f64).exp();
    /// assert!(g.approx_eq(&TransferFunction::new_discrete(&[1.0 - p], &[1.0, -p], 0.1)?, 1e-14));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn c2d(&self, ts: f64, method: C2d) -> Result<TransferFunction> {
        self.check()?;
        check_positive("sample time Ts", ts)?;
        if method == C2d::Matched {
            return c2d::matched(self, ts);
        }
        if let Some((alpha, t)) = c2d::bilinear_family(method, ts)? {
            if self.is_discrete() {
                // the state-space route says what is wrong
                return self
                    .to_state_space()?
                    .c2d(ts, method)?
                    .transfer_function(0, 0);
            }
            return c2d::bilinear_tf(self, ts, alpha, t);
        }
        self.to_state_space()?
            .c2d(ts, method)?
            .transfer_function(0, 0)
    }

    /// The continuous-time transfer function of a discrete one by `method`: Tustin's inverse
    /// by substituting `z = (1 + s Ts/2) / (1 − s Ts/2)` into the coefficients; the
    /// zero-order hold's through a realisation — the real modal one for simple poles (the
    /// logarithm block by block, well conditioned), the controllable canonical one otherwise.
    ///
    /// # Errors
    /// As [`StateSpace::d2c`]; [`Error::Improper`](crate::Error::Improper) for an improper
    /// transfer function with `D2c::Zoh`.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[4.0], &[1.0, 1.2, 4.0])?;
    /// for (there, back) in [(C2d::Zoh, D2c::Zoh), (C2d::Tustin, D2c::Tustin)] {
    ///     assert!(g.c2d(0.1, there)?.d2c(back)?.approx_eq(&g, 1e-12));
    /// }
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn d2c(&self, method: D2c) -> Result<TransferFunction> {
        d2c::tf_d2c(self, method)
    }
}
