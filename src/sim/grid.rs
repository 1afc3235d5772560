//! The time grid of a fixed-step run.
//!
//! A run from `t0` to `t_end` with (maximum) step `h` takes `n = ceil((t_end − t0) / h)` steps
//! of exactly `dt = (t_end − t0) / n`; the k-th time is `t0 + k·dt` — one multiplication, no
//! accumulation, so times do not drift by repeated addition — and the last sample is exactly
//! `t_end`.

use crate::error::{Error, Result};
use crate::limits::MAX_STEPS;
use crate::linalg::tolerance::GRID_STEP_ROUNDING;

/// A [`Grid`] as serialised, checked on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawGrid {
    t0: f64,
    t_end: f64,
    n_steps: usize,
}

#[cfg(feature = "serde")]
impl TryFrom<RawGrid> for Grid {
    type Error = Error;
    fn try_from(r: RawGrid) -> Result<Grid> {
        for (name, v) in [("start time t0", r.t0), ("end time t_end", r.t_end)] {
            crate::error::check_finite(name, &[v])?;
        }
        if r.t_end < r.t0 {
            return Err(Error::InvalidParameter {
                name: "end time t_end".into(),
                value: r.t_end,
                reason: "must not be before the start time".into(),
            });
        }
        crate::error::check_limit("steps of the grid", r.n_steps as f64, MAX_STEPS as f64)?;
        if (r.n_steps == 0) != (r.t_end == r.t0) {
            return Err(Error::Invalid {
                what: format!(
                    "a grid of {} steps from {} to {}: a non-empty span needs steps, an empty \
                     one none",
                    r.n_steps,
                    crate::error::num(r.t0),
                    crate::error::num(r.t_end)
                ),
            });
        }
        Ok(Grid {
            t0: r.t0,
            t_end: r.t_end,
            n_steps: r.n_steps,
        })
    }
}

/// The time grid of a run: `n_steps` steps of `dt` from `t0`, `t_k = t0 + k·dt`,
/// `dt = (t_end − t0) / n_steps`, the last sample exactly `t_end`.
///
/// Deserialisation (feature `serde`) checks what [`Grid::new`] guarantees: finite times,
/// `t_end >= t0`, at least one step over a non-empty span (none over an empty one), at most
/// [`MAX_STEPS`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawGrid"))]
pub struct Grid {
    /// Start time.
    pub t0: f64,
    /// End time (the last sample lands exactly here).
    pub t_end: f64,
    /// Number of steps (samples are `n_steps + 1`).
    pub n_steps: usize,
}

impl Grid {
    /// The grid from `t0` to `t_end` for a (maximum) step `h` (see the [module docs](self)). A
    /// step quotient `(t_end − t0) / h` within `1e-12` (relative) of an integer counts as that
    /// integer: `h = 0.1` over 1.1 s takes 11 steps, although `1.1 / 0.1` rounds to
    /// 11.000000000000002; the step taken then exceeds `h` by at most that fraction.
    ///
    /// A step larger than the span gives one step of the span (never zero steps).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a time is not finite or `t_end < t0`, or if `h` is not
    /// positive and finite; [`Error::TooLarge`] if the run would need more than [`MAX_STEPS`]
    /// steps (checked before any work: `step(&g, 1e12)` with `h = 1e-3` is refused at once).
    ///
    /// ```
    /// use dynsys::sim::Grid;
    /// let g = Grid::new(0.1, 0.0, 1.1)?;
    /// assert_eq!(g.n_steps, 11);
    /// assert_eq!(g.time(11), 1.1);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn new(h: f64, t0: f64, t_end: f64) -> Result<Grid> {
        crate::error::check_positive("step size h", h)?;
        for (name, v) in [("start time t0", t0), ("end time t_end", t_end)] {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be finite".into(),
                });
            }
        }
        if t_end < t0 {
            return Err(Error::InvalidParameter {
                name: "end time t_end".into(),
                value: t_end,
                reason: format!(
                    "must not be before the start time {}",
                    crate::error::num(t0)
                ),
            });
        }
        let span = t_end - t0;
        let q = span / h;
        let r = q.round();
        let steps = if (q - r).abs() <= GRID_STEP_ROUNDING * r.max(1.0) {
            r
        } else {
            q.ceil()
        };
        // a span shorter than the step is one step, not none
        let steps = if span > 0.0 { steps.max(1.0) } else { 0.0 };
        crate::error::check_limit(
            format_args!(
                "steps of the run from t = {} to t_end = {} with h = {}",
                crate::error::Num(t0),
                crate::error::Num(t_end),
                crate::error::Num(h)
            ),
            steps,
            MAX_STEPS as f64,
        )?;
        Ok(Grid {
            t0,
            t_end,
            n_steps: steps as usize,
        })
    }

    /// The samples of a discrete-time model with sample time `ts` from `t0` up to `t_end`:
    /// `t_k = t0 + k·Ts` for `k = 0 … n`, `n = ⌊(t_end − t0) / Ts⌋` (a quotient within `1e-12`
    /// of an integer counting as that integer, as in [`new`](Self::new)); the last sample, at
    /// `t0 + n·Ts`, is at or before `t_end` (to rounding). The grid's end is chosen (within a
    /// few ulp of `t0 + n·Ts`) so that its step [`dt`](Self::dt) is `ts` itself: the times are
    /// `t0 + k·ts` as python-control's `arange`, and an input sampled at `k·ts` is read at
    /// its own sample.
    ///
    /// # Errors
    /// As [`new`](Self::new) (with `ts` for `h`).
    ///
    /// ```
    /// use dynsys::sim::Grid;
    /// let g = Grid::sampled(0.1, 0.0, 1.05)?;
    /// assert_eq!((g.n_steps, g.time(10)), (10, 1.0));
    /// assert_eq!(Grid::sampled(0.1, 0.0, 1.1)?.n_steps, 11);      // 1.1 / 0.1 = 11.000000000000002
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn sampled(ts: f64, t0: f64, t_end: f64) -> Result<Grid> {
        let g = Grid::new(ts, t0, t_end)?;
        let q = (t_end - t0) / ts;
        let r = q.round();
        let n = if (q - r).abs() <= GRID_STEP_ROUNDING * r.max(1.0) {
            r
        } else {
            q.floor()
        };
        let n_steps = (n as usize).min(g.n_steps);
        if n_steps == 0 {
            return Ok(Grid {
                t0,
                t_end: t0,
                n_steps,
            });
        }
        // (end − t0) / n rounds to ts for an end within a few ulp of t0 + n ts
        let k = n_steps as f64;
        let mut end = t0 + k * ts;
        for _ in 0..16 {
            let dt = (end - t0) / k;
            if dt == ts {
                break;
            }
            end = if dt < ts {
                end.next_up()
            } else {
                end.next_down()
            };
        }
        Ok(Grid {
            t0,
            t_end: end,
            n_steps,
        })
    }

    /// Step actually taken: `(t_end − t0) / n_steps` (0 for an empty run).
    pub fn dt(&self) -> f64 {
        if self.n_steps == 0 {
            0.0
        } else {
            (self.t_end - self.t0) / self.n_steps as f64
        }
    }

    /// Time of sample `k`: `t0 + k·dt`, exactly `t_end` for `k >= n_steps`.
    #[inline(always)]
    pub fn time(&self, k: usize) -> f64 {
        if k >= self.n_steps {
            self.t_end
        } else {
            self.t0 + index_f64(k) * self.dt()
        }
    }

    /// Number of samples a run on this grid records when it keeps every `every`-th one
    /// (samples 0, every, 2·every, … and always the last).
    pub fn n_recorded(&self, every: usize) -> usize {
        let (n, every) = (self.n_steps, every.max(1));
        n / every + 1 + usize::from(!n.is_multiple_of(every))
    }
}

/// A step index as `f64`: the value of `k as f64` for every `k` below 2⁶³ (a grid has at most
/// [`MAX_STEPS`] steps), converted through `i64` — one instruction on x86-64, where the
/// conversion of an unsigned integer takes five without AVX-512 (callgrind: 4 of a step's
/// instructions where a run computes the time of every step).
#[inline(always)]
pub(crate) fn index_f64(k: usize) -> f64 {
    debug_assert!(k < 1 << 63);
    k as i64 as f64
}
