//! Linearisation along a nominal trajectory: the linear time-varying model `A*(t)`, `B*(t)`
//! (Example 4-9-3, 4-275) and the exact Jacobians of one RK4 step.

use nalgebra::DMatrix;
use num_dual::Dual64;

use super::{ad_jacobians, check_matrix};
use crate::error::{Error, Result, check_finite};
use crate::sim::{Dynamics, Input, Response, Rk4, Rk4Work, Scalar};
use crate::ss::StateSpace;

/// A linear time-varying model `dx/dt = A(t) x + B(t) u`, `y = C(t) x + D(t) u`, given by
/// samples on a time grid and interpolated linearly in between (exact for coefficients affine
/// in t, such as `B*(t) = [0, 1 − t]ᵀ` of (4-275); otherwise the interpolation error is
/// `O(Δt²)`). Outside the grid the end samples are held.
///
/// It implements [`Dynamics`], so [`Rk4`] simulates it; [`Ltv::simulate`] does so with a
/// check that the run stays on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Ltv {
    times: Vec<f64>,
    a: Vec<DMatrix<f64>>,
    b: Vec<DMatrix<f64>>,
    c: Vec<DMatrix<f64>>,
    d: Vec<DMatrix<f64>>,
    n: usize,
    m: usize,
    p: usize,
}

impl Ltv {
    /// Builds the model from samples `A(t_k)`, `B(t_k)`, `C(t_k)`, `D(t_k)` at strictly
    /// increasing times `t_k`.
    ///
    /// ```
    /// use dynsys::linearize::Ltv;
    /// use nalgebra::dmatrix;
    /// // (4-275) sampled at t = 0 and t = 1
    /// let a = vec![dmatrix![0.0, 2.0; 0.0, 0.0]; 2];
    /// let b = vec![dmatrix![0.0; 1.0], dmatrix![0.0; 0.0]];
    /// let c = vec![dmatrix![1.0, 0.0; 0.0, 1.0]; 2];
    /// let d = vec![dmatrix![0.0; 0.0]; 2];
    /// let ltv = Ltv::new(vec![0.0, 1.0], a, b, c, d)?;
    /// assert_eq!(ltv.at(0.25)?.b()[(1, 0)], 0.75);     // 1 - t
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Empty`] without samples; [`Error::LengthMismatch`] if the numbers of
    /// samples differ, [`Error::DimensionMismatch`] if a matrix does not fit the first
    /// sample's sizes; [`Error::NonFinite`] for a non-finite time, [`Error::NonFiniteEntry`]
    /// for a non-finite entry; [`Error::Invalid`] for times that
    /// do not increase strictly.
    pub fn new(
        times: Vec<f64>,
        a: Vec<DMatrix<f64>>,
        b: Vec<DMatrix<f64>>,
        c: Vec<DMatrix<f64>>,
        d: Vec<DMatrix<f64>>,
    ) -> Result<Ltv> {
        if times.is_empty() {
            return Err(Error::Empty {
                what: "sample times of the time-varying model".into(),
            });
        }
        check_finite("sample times of the time-varying model", &times)?;
        if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::Invalid {
                what: format!(
                    "sample times must increase strictly: t[{}] = {} follows t[{k}] = {}",
                    k + 1,
                    times[k + 1],
                    times[k]
                ),
            });
        }
        let ns = times.len();
        for (name, v) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if v.len() != ns {
                return Err(Error::LengthMismatch {
                    what: format!("samples of {name}(t) (one per sample time)"),
                    expected: ns,
                    found: v.len(),
                });
            }
        }
        // the first sample fixes the sizes; StateSpace::new checks they fit together
        let s0 = StateSpace::new(a[0].clone(), b[0].clone(), c[0].clone(), d[0].clone())?;
        let (n, m, p) = (s0.n_states(), s0.n_inputs(), s0.n_outputs());
        for k in 0..ns {
            for (name, mat, want) in [
                ("A", &a[k], (n, n)),
                ("B", &b[k], (n, m)),
                ("C", &c[k], (p, n)),
                ("D", &d[k], (p, m)),
            ] {
                if mat.shape() != want {
                    return Err(Error::DimensionMismatch {
                        what: format!("{name}(t) at sample {k} (t = {})", times[k]),
                        expected: want,
                        found: mat.shape(),
                    });
                }
                check_matrix(&format!("{name}(t) at sample {k} (t = {})", times[k]), mat)?;
            }
        }
        Ok(Ltv {
            times,
            a,
            b,
            c,
            d,
            n,
            m,
            p,
        })
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.times.len()
    }
    /// `A(t_k)` for every sample.
    pub fn a_samples(&self) -> &[DMatrix<f64>] {
        &self.a
    }
    /// `B(t_k)` for every sample.
    pub fn b_samples(&self) -> &[DMatrix<f64>] {
        &self.b
    }
    /// `C(t_k)` for every sample.
    pub fn c_samples(&self) -> &[DMatrix<f64>] {
        &self.c
    }
    /// `D(t_k)` for every sample.
    pub fn d_samples(&self) -> &[DMatrix<f64>] {
        &self.d
    }

    /// The frozen-time LTI model of sample `k`.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for `k >= n_samples()`.
    pub fn sample(&self, k: usize) -> Result<StateSpace> {
        if k >= self.times.len() {
            return Err(Error::IndexOutOfRange {
                what: "sample".into(),
                index: k,
                len: self.times.len(),
            });
        }
        StateSpace::new(
            self.a[k].clone(),
            self.b[k].clone(),
            self.c[k].clone(),
            self.d[k].clone(),
        )
    }

    /// Sample index `k` and weight `w` with `t ≈ (1 − w) t_k + w t_{k+1}`, clamped to the grid.
    fn locate(&self, t: f64) -> (usize, f64) {
        let ns = self.times.len();
        if ns == 1 || t.is_nan() || t <= self.times[0] {
            return (0, 0.0);
        }
        if t >= self.times[ns - 1] {
            return (ns - 2, 1.0);
        }
        let k = self.times.partition_point(|&s| s <= t).saturating_sub(1);
        let k = k.min(ns - 2);
        let w = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        (k, w.clamp(0.0, 1.0))
    }

    fn lerp(v: &[DMatrix<f64>], k: usize, w: f64) -> DMatrix<f64> {
        if w == 0.0 || v.len() == 1 {
            v[k].clone()
        } else {
            &v[k] * (1.0 - w) + &v[k + 1] * w
        }
    }

    /// The frozen-time LTI model at time `t`, interpolated linearly between samples.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `t` is not finite or lies outside the sample times.
    pub fn at(&self, t: f64) -> Result<StateSpace> {
        self.check_time("time t", t)?;
        let (k, w) = self.locate(t);
        StateSpace::new(
            Self::lerp(&self.a, k, w),
            Self::lerp(&self.b, k, w),
            Self::lerp(&self.c, k, w),
            Self::lerp(&self.d, k, w),
        )
    }

    fn check_time(&self, name: &str, t: f64) -> Result<()> {
        let (t0, t1) = (self.times[0], self.times[self.times.len() - 1]);
        if !t.is_finite() || t < t0 || t > t1 {
            return Err(Error::InvalidParameter {
                name: name.into(),
                value: t,
                reason: format!("must lie within the model's sample times [{t0}, {t1}]"),
            });
        }
        Ok(())
    }

    /// Simulates the model with [`Rk4`] from `x0` at t = 0 to `t_end` under `input`. The run
    /// must stay within the sample times.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `[0, t_end]` is not within the sample times; otherwise
    /// as [`Rk4::run`].
    pub fn simulate<I: Input + ?Sized>(
        &self,
        sim: &Rk4,
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        self.check_time("start time 0", 0.0)?;
        self.check_time("end time t_end", t_end)?;
        sim.forced_response(self, input, x0, t_end)
    }
}

impl Dynamics for Ltv {
    fn n_states(&self) -> usize {
        self.n
    }
    fn n_inputs(&self) -> usize {
        self.m
    }
    fn n_outputs(&self) -> usize {
        self.p
    }
    fn derivatives<T: Scalar>(&self, t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        let (k, w) = self.locate(t);
        lerp_apply(&self.a, &self.b, k, w, x, u, dx);
    }
    fn outputs<T: Scalar>(&self, t: f64, x: &[T], u: &[T], y: &mut [T]) {
        let (k, w) = self.locate(t);
        lerp_apply(&self.c, &self.d, k, w, x, u, y);
    }
}

/// `out = M(t) x + N(t) u` with `M(t) = (1 − w) M_k + w M_{k+1}` (same for N).
fn lerp_apply<T: Scalar>(
    ms: &[DMatrix<f64>],
    ns: &[DMatrix<f64>],
    k: usize,
    w: f64,
    x: &[T],
    u: &[T],
    out: &mut [T],
) {
    let two = w != 0.0 && ms.len() > 1;
    let coef = |v: &[DMatrix<f64>], i: usize, j: usize| {
        if two {
            (1.0 - w) * v[k][(i, j)] + w * v[k + 1][(i, j)]
        } else {
            v[k][(i, j)]
        }
    };
    for (i, oi) in out.iter_mut().enumerate() {
        let mut acc = T::from(0.0);
        for (j, xj) in x.iter().enumerate() {
            acc += *xj * coef(ms, i, j);
        }
        for (j, uj) in u.iter().enumerate() {
            acc += *uj * coef(ns, i, j);
        }
        *oi = acc;
    }
}

/// The result of [`linearize_trajectory`]: the nominal trajectory, the time-varying
/// linearisation on its grid, and the Jacobians of each RK4 step.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryLinearization {
    nominal: Response,
    inputs: Vec<Vec<f64>>,
    ltv: Ltv,
    step_a: Vec<DMatrix<f64>>,
    step_b: Vec<DMatrix<f64>>,
    h: f64,
}

impl TrajectoryLinearization {
    /// The grid times `t_k`.
    pub fn times(&self) -> &[f64] {
        self.nominal.times()
    }
    /// The nominal run (states `x0(t_k)` and outputs), computed with [`Rk4`].
    pub fn nominal(&self) -> &Response {
        &self.nominal
    }
    /// Nominal state `i` over the grid, `x0_i(t_k)` (empty for a bad index).
    pub fn nominal_state(&self, i: usize) -> &[f64] {
        self.nominal.state(i)
    }
    /// Nominal input `j` over the grid, `u0_j(t_k)` (empty for a bad index).
    pub fn nominal_input(&self, j: usize) -> &[f64] {
        self.inputs.get(j).map_or(&[], |v| v.as_slice())
    }
    /// The time-varying linear model `A*(t_k)`, `B*(t_k)`, `C*(t_k)`, `D*(t_k)`.
    pub fn ltv(&self) -> &Ltv {
        &self.ltv
    }
    /// The time-varying linear model, by value.
    pub fn into_ltv(self) -> Ltv {
        self.ltv
    }
    /// The step actually taken on the grid.
    pub fn step_size(&self) -> f64 {
        self.h
    }
    /// `∂x_{k+1}/∂x_k` of each RK4 step along the nominal trajectory (one per step,
    /// `n_samples − 1` of them): the discrete linearisation that matches the integrator.
    pub fn step_a(&self) -> &[DMatrix<f64>] {
        &self.step_a
    }
    /// `∂x_{k+1}/∂u_k` of each RK4 step, for an input perturbation `Δu_k` held constant over
    /// the step (added to all three input samples of [`Rk4::step`]).
    pub fn step_b(&self) -> &[DMatrix<f64>] {
        &self.step_b
    }
}

fn at_sample(e: Error, k: usize, t: f64) -> Error {
    match e {
        Error::NonFinite { what, index, value } => Error::NonFinite {
            what: format!("{what} at grid sample {k} (t = {})", crate::error::num(t)),
            index,
            value,
        },
        Error::NonFiniteEntry {
            what,
            row,
            column,
            value,
        } => Error::NonFiniteEntry {
            what: format!("{what} at grid sample {k} (t = {})", crate::error::num(t)),
            row,
            column,
            value,
        },
        other => other,
    }
}

/// Linearises `model` along the nominal trajectory that starts at `x0` (t = 0) under the
/// nominal input `r0(t)` (4-236 … 4-240).
///
/// The nominal trajectory `x0(t)` is computed with `sim` (the crate's RK4) on its grid from 0
/// to `t_end`; at each grid time the exact `A*(t_k) = ∂f/∂x`, `B*(t_k) = ∂f/∂u` (and the
/// output Jacobians) form an [`Ltv`]. Along the same grid, each RK4 step map
/// `x_{k+1} = Φ_k(x_k, u_k)` is differentiated exactly with dual numbers
/// ([`TrajectoryLinearization::step_a`], [`step_b`](TrajectoryLinearization::step_b)).
///
/// ```
/// use dynsys::linearize::linearize_trajectory;
/// use dynsys::prelude::*;
/// /// Example 4-9-3: x1' = -1/x2^2 (4-266), x2' = u x1 (4-267)
/// struct Ex493;
/// impl Dynamics for Ex493 {
///     fn n_states(&self) -> usize { 2 }
///     fn n_inputs(&self) -> usize { 1 }
///     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
///         dx[0] = -(x[1] * x[1]).recip();
///         dx[1] = u[0] * x[0];
///     }
/// }
/// let tl = linearize_trajectory(&Ex493, &Rk4::new(0.01)?, &|_t: f64| 0.0, &[1.0, 1.0], 0.5)?;
/// let k = tl.times().len() - 1;                      // t = 0.5
/// assert!((tl.nominal_state(0)[k] - 0.5).abs() < 1e-12);  // x01 = 1 - t (4-270)
/// let b = &tl.ltv().b_samples()[k];
/// assert!((b[(1, 0)] - 0.5).abs() < 1e-12);          // B*(t) = [0, 1 - t] (4-275)
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// As [`Rk4::run`] for the nominal run; [`Error::NonFinite`] for a non-finite nominal input,
/// [`Error::NonFiniteEntry`] for a non-finite Jacobian entry (naming the matrix, its row and
/// column, and the grid sample).
pub fn linearize_trajectory<D: Dynamics + ?Sized, I: Input + ?Sized>(
    model: &D,
    sim: &Rk4,
    nominal_input: &I,
    x0: &[f64],
    t_end: f64,
) -> Result<TrajectoryLinearization> {
    let grid = sim.grid(0.0, t_end)?;
    // what the linearisation stores: per sample A, B, C, D and the step Jacobians
    let (n, m, p) = (
        model.n_states() as f64,
        model.n_inputs() as f64,
        model.n_outputs() as f64,
    );
    crate::limits::check_storage(
        format_args!(
            "matrices of the trajectory linearisation ({} samples)",
            grid.n_steps + 1
        ),
        (grid.n_steps as f64 + 1.0) * (2.0 * n * n + 2.0 * n * m + p * n + p * m + m),
    )?;
    let nominal = sim.forced_response(model, nominal_input, x0, t_end)?;
    let h = grid.dt();
    let (n, m) = (model.n_states(), model.n_inputs());
    let ns = nominal.n_samples();
    if ns != grid.n_steps + 1 {
        return Err(Error::Invalid {
            what: format!(
                "the nominal run has {ns} samples where the grid has {}",
                grid.n_steps + 1
            ),
        });
    }
    let times = nominal.times().to_vec();
    let state_at = |k: usize| -> Vec<f64> { (0..n).map(|i| nominal.state(i)[k]).collect() };
    let input_at = |t: f64| -> Vec<f64> {
        let mut u = vec![0.0; m];
        nominal_input.eval(t, &mut u);
        u
    };
    let mut inputs = vec![Vec::with_capacity(ns); m];
    let (mut a, mut b, mut c, mut d) = (
        Vec::with_capacity(ns),
        Vec::with_capacity(ns),
        Vec::with_capacity(ns),
        Vec::with_capacity(ns),
    );
    for (k, &t) in times.iter().enumerate() {
        let u = input_at(t);
        check_finite(&format!("nominal input at t = {t}"), &u)?;
        for (j, uj) in u.iter().enumerate() {
            inputs[j].push(*uj);
        }
        let jac = ad_jacobians(model, t, &state_at(k), &u).map_err(|e| at_sample(e, k, t))?;
        a.push(jac.a);
        b.push(jac.b);
        c.push(jac.c);
        d.push(jac.d);
    }
    let ltv = Ltv::new(times.clone(), a, b, c, d)?;

    let mut step_a = Vec::with_capacity(ns.saturating_sub(1));
    let mut step_b = Vec::with_capacity(ns.saturating_sub(1));
    let dual = |v: &[f64]| -> Vec<Dual64> { v.iter().map(|&r| Dual64::new(r, 0.0)).collect() };
    let mut xn = vec![Dual64::new(0.0, 0.0); n];
    let mut work = Rk4Work::<Dual64>::new(n);
    for (k, &t) in times.iter().enumerate().take(ns.saturating_sub(1)) {
        let xk = state_at(k);
        let (ua, um, ub) = (
            input_at(t),
            input_at(t + 0.5 * h),
            input_at(grid.time(k + 1)),
        );
        check_finite(&format!("nominal input at t = {}", t + 0.5 * h), &um)?;
        let (mut xd, mut uad, mut umd, mut ubd) = (dual(&xk), dual(&ua), dual(&um), dual(&ub));
        let mut sa = DMatrix::zeros(n, n);
        let mut sb = DMatrix::zeros(n, m);
        for j in 0..n + m {
            if j < n {
                xd[j].eps = 1.0;
            } else {
                for v in [&mut uad, &mut umd, &mut ubd] {
                    v[j - n].eps = 1.0;
                }
            }
            xn.copy_from_slice(&xd);
            Rk4::step(model, t, h, &mut xn, &uad, &umd, &ubd, &mut work)?;
            for i in 0..n {
                if j < n {
                    sa[(i, j)] = xn[i].eps;
                } else {
                    sb[(i, j - n)] = xn[i].eps;
                }
            }
            if j < n {
                xd[j].eps = 0.0;
            } else {
                for v in [&mut uad, &mut umd, &mut ubd] {
                    v[j - n].eps = 0.0;
                }
            }
        }
        check_matrix("RK4-step Jacobian ∂x_{k+1}/∂x_k", &sa).map_err(|e| at_sample(e, k, t))?;
        check_matrix("RK4-step Jacobian ∂x_{k+1}/∂u_k", &sb).map_err(|e| at_sample(e, k, t))?;
        step_a.push(sa);
        step_b.push(sb);
    }
    Ok(TrajectoryLinearization {
        nominal,
        inputs,
        ltv,
        step_a,
        step_b,
        h,
    })
}
