//! The RK4 core against independent oracles: the textbook four-stage loop, the matrix
//! exponential, closed forms, counters.
use std::cell::Cell;

use dynsys::models::dc_motor::DcMotorParams;
use dynsys::models::pendulum::Pendulum;
use dynsys::prelude::*;
use dynsys::sim::{AsDynamics, FnInputs, Grid, OnInput, Rk4Work, Zero};
use nalgebra::{DMatrix, DVector};

use crate::common::lti::*;

/// Smooth multi-input test signal u_j(t) = sin((j + 1) t) + 0.5.
fn smooth_u(m: usize) -> impl Fn(f64) -> DVector<f64> {
    move |t| DVector::from_fn(m, |j, _| ((j + 1) as f64 * t).sin() + 0.5)
}

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// Fast path (fixed-size kernels for small sizes, gemv kernel otherwise) against the
/// textbook loop: rounding only. Tolerances from the issue: one step 1e-14, 1e4 steps 1e-12.
#[test]
fn fast_path_equals_plain_rk4() {
    let mut rng = Rng::new(7);
    let sizes = [
        (1, 1, 1),
        (2, 2, 3),
        (3, 1, 1),
        (3, 2, 3),
        (4, 2, 4),
        (3, 3, 1),
        (5, 1, 2),
        (10, 2, 2),
        (16, 1, 1),
    ];
    for &(n, m, p) in &sizes {
        let ss = random_stable(&mut rng, n, m, p, 0.5);
        let x0 = DVector::from_fn(n, |_, _| rng.uniform());
        let h = 0.01;
        let u = smooth_u(m);
        let input = FnInputs::new(m, |t, out: &mut [f64]| {
            for (j, o) in out.iter_mut().enumerate() {
                *o = ((j + 1) as f64 * t).sin() + 0.5;
            }
        });
        let sim = Rk4::new(h).unwrap();
        for (steps, tol) in [(1usize, 1e-14), (10_000, 1e-12)] {
            let t_end = steps as f64 * h;
            assert_eq!(sim.grid(0.0, t_end).unwrap().n_steps, steps);
            let r = sim
                .forced_response(&ss, &input, x0.as_slice(), t_end)
                .unwrap();
            let fast = DVector::from_fn(n, |i, _| *r.state(i).last().unwrap());
            let plain = plain_rk4(&ss, &u, &x0, h, steps);
            let e = rel(&fast, &plain);
            println!("n={n} m={m} p={p} steps={steps}: rel diff {e:e}");
            assert!(e <= tol, "n={n} m={m} p={p} steps={steps}: rel diff {e:e}");
            // outputs are C x + D u at the last sample
            let y = ss.c() * &plain + ss.d() * u(t_end);
            for i in 0..p {
                let yi = *r.output(i).last().unwrap();
                assert!((yi - y[i]).abs() <= 1e-11 * (1.0 + y.norm()), "output {i}");
            }
        }
    }
}

#[test]
fn in_place_twin_is_bit_identical() {
    let mut rng = Rng::new(11);
    let sim = Rk4::new(1e-3).unwrap();
    let mut reused = Response::default();
    // a bigger run first, so the reused response has other sizes and stale values
    let big = random_stable(&mut rng, 8, 2, 3, 0.3);
    sim.run(
        &big,
        &StepInput::unit().on(0, 2),
        &[0.3; 8],
        2.0,
        Record::all().reuse(&mut reused),
    )
    .unwrap();
    for &(n, m, p) in &[(3, 1, 1), (3, 2, 3), (6, 2, 2)] {
        let ss = random_stable(&mut rng, n, m, p, 0.3);
        let x0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let u = dynsys::sim::Sine {
            amplitude: 1.0,
            omega: 3.0,
            phase: 0.2,
        }
        .on(0, m);
        let a = sim.forced_response(&ss, &u, &x0, 1.0).unwrap();
        sim.run(&ss, &u, &x0, 1.0, Record::all().reuse(&mut reused))
            .unwrap();
        assert_eq!(a, reused);
        let s = sim.step_response(&ss, 0, 1.0).unwrap();
        let zeros = vec![0.0; n];
        sim.run(
            &ss,
            &StepInput::unit().on(0, m),
            &zeros,
            1.0,
            Record::all().reuse(&mut reused),
        )
        .unwrap();
        assert_eq!(s, reused);
        let nl = sim.forced_response(&AsDynamics(&ss), &u, &x0, 1.0).unwrap();
        sim.run(
            &AsDynamics(&ss),
            &u,
            &x0,
            1.0,
            Record::all().reuse(&mut reused),
        )
        .unwrap();
        assert_eq!(nl, reused);
    }
}

/// The samples a stream of `ss` under `u` is handed, as bits: `(t, x, y)` each.
fn streamed_bits(
    sim: &Rk4,
    ss: &StateSpace,
    u: &dyn dynsys::sim::Input,
    x0: &[f64],
    t_end: f64,
) -> Vec<(u64, Vec<u64>, Vec<u64>)> {
    let mut seen = Vec::new();
    sim.run(
        ss,
        u,
        x0,
        t_end,
        Record::all().stream(|t, x, y| {
            let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect();
            seen.push((t.to_bits(), bits(x), bits(y)));
        }),
    )
    .unwrap();
    seen
}

/// Asserts that the response `r` holds the samples `seen`, bit for bit.
fn assert_same_samples(r: &Response, seen: &[(u64, Vec<u64>, Vec<u64>)], what: &str) {
    assert_eq!(seen.len(), r.n_samples(), "{what}");
    for (k, (t, x, y)) in seen.iter().enumerate() {
        assert_eq!(*t, r.times()[k].to_bits(), "{what}, sample {k}: time");
        for (i, xi) in x.iter().enumerate() {
            assert_eq!(*xi, r.state(i)[k].to_bits(), "{what}, sample {k}: x{i}");
        }
        for (i, yi) in y.iter().enumerate() {
            assert_eq!(*yi, r.output(i)[k].to_bits(), "{what}, sample {k}: y{i}");
        }
    }
}

/// A smooth (not held) input recorded every step: the samples of a response (written
/// straight into its storage for 1–4 states and one output) are those a stream is handed, bit
/// for bit — times, states and outputs — over many folds of the state (64 steps each) and the
/// grid's last step (`t_end`); 5 states and two outputs take the sink's path as controls.
#[test]
fn smooth_inputs_stored_equal_streamed_bit_for_bit() {
    let mut rng = Rng::new(23);
    let sim = Rk4::new(1e-3).unwrap();
    for &(n, p) in &[(1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (3, 2)] {
        let ss = random_stable(&mut rng, n, 1, p, 0.3);
        let x0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let u = dynsys::sim::Sine {
            amplitude: 1.5,
            omega: 7.0,
            phase: 0.3,
        };
        // t_end not a whole number of steps: the last step is shorter
        let t_end = 0.9005;
        let r = sim.run(&ss, &u, &x0, t_end, Record::all()).unwrap();
        let seen = streamed_bits(&sim, &ss, &u, &x0, t_end);
        assert!(r.n_samples() > 5 * 64);
        assert_same_samples(&r, &seen, &format!("size {n}/{p}"));
    }
}

/// Held inputs recorded every step (a response's storage written straight through the folds
/// of the state for 1–4 states and one output; a stream checked step by step): the same
/// samples, bit for bit, over thousands of steps — many folds (64 steps each) and several
/// blocks of the driver's finiteness check — from a nonzero state, and from rest under a
/// step that comes later (the fold count starts when the state leaves rest), with a short
/// last step. A reused response (sized by a longer run first) gives them too.
#[test]
fn held_inputs_stored_equal_streamed_bit_for_bit() {
    let mut rng = Rng::new(29);
    let sim = Rk4::new(1e-3).unwrap();
    let mut reused = Response::default();
    for &(n, p) in &[(1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (3, 2)] {
        let ss = random_stable(&mut rng, n, 1, p, 0.3);
        let x0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let rest = vec![0.0; n];
        let t_end = 3.2005;
        let late = StepInput {
            amplitude: 0.7,
            start: 0.0373,
        };
        for (u, x0, what) in [
            (StepInput::unit(), &x0, "unit step"),
            (late, &rest, "late step from rest"),
        ] {
            let what = format!("size {n}/{p}, {what}");
            let r = sim.run(&ss, &u, x0, t_end, Record::all()).unwrap();
            assert!(r.n_samples() > 3 * 1024, "{what}");
            let seen = streamed_bits(&sim, &ss, &u, x0, t_end);
            assert_same_samples(&r, &seen, &what);
            sim.run(&ss, &u, x0, 2.0 * t_end, Record::all().reuse(&mut reused))
                .unwrap();
            sim.run(&ss, &u, x0, t_end, Record::all().reuse(&mut reused))
                .unwrap();
            assert_same_samples(&reused, &seen, &format!("{what}, reused"));
        }
    }
}

/// Helper: one signal on input `i` of `m`.
trait On: Sized + dynsys::sim::Input {
    fn on(self, index: usize, n: usize) -> OnInput<Self> {
        OnInput {
            signal: self,
            index,
            n,
        }
    }
}
impl<T: dynsys::sim::Input> On for T {}

#[test]
fn linear_model_through_nonlinear_path_equals_lti_path() {
    let mut rng = Rng::new(5);
    for &(n, m, p) in &[(2, 1, 1), (4, 2, 3), (7, 3, 2)] {
        let ss = random_stable(&mut rng, n, m, p, 0.4);
        let x0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let u = FnInputs::new(m, |t, out: &mut [f64]| {
            for (j, o) in out.iter_mut().enumerate() {
                *o = (t * (j + 2) as f64).cos();
            }
        });
        let sim = Rk4::new(2e-3).unwrap();
        let lti = sim.forced_response(&ss, &u, &x0, 5.0).unwrap();
        let nl = sim.forced_response(&AsDynamics(&ss), &u, &x0, 5.0).unwrap();
        assert_eq!(lti.times(), nl.times());
        for i in 0..n {
            let d = max_abs_diff(lti.state(i), nl.state(i));
            assert!(d < 1e-12, "state {i}: {d:e}");
        }
        for i in 0..p {
            let d = max_abs_diff(lti.output(i), nl.output(i));
            assert!(d < 1e-12, "output {i}: {d:e}");
        }
    }
}

/// log2 of successive error ratios when halving h.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

#[test]
fn fourth_order_on_dc_motor() {
    // unit voltage step on ea, TL = 0, exact answer by the augmented matrix exponential
    let motor = dc_motor();
    let t_end = 0.02;
    let exact = exact_constant_input(&motor, &[0.0; 3], &[1.0, 0.0], t_end);
    let mut errors = Vec::new();
    for h in [2e-4, 1e-4, 5e-5] {
        let r = Rk4::new(h)
            .unwrap()
            .step_response(&motor, 0, t_end)
            .unwrap();
        let e = (0..3)
            .map(|i| (r.state(i).last().unwrap() - exact[i]).abs() / exact[i].abs())
            .fold(0.0, f64::max);
        errors.push(e);
    }
    let o = orders(&errors);
    println!("dc motor errors {errors:?}, log2 ratios {o:?}");
    assert!(errors[2] > 1e-13, "must be above round-off: {errors:?}");
    for r in o {
        assert!((3.8..=4.2).contains(&r), "log2 ratio {r}");
    }
}

#[test]
fn fourth_order_on_harmonic_oscillator() {
    let osc = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]),
        DMatrix::zeros(2, 1),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let t_end = 10.0;
    // closed form x = (cos t, -sin t), and the matrix exponential agrees
    let exact = exact_constant_input(&osc, &[1.0, 0.0], &[0.0], t_end);
    assert!((exact[0] - t_end.cos()).abs() < 1e-13 && (exact[1] + t_end.sin()).abs() < 1e-13);
    let mut errors = Vec::new();
    for h in [0.1, 0.05, 0.025, 0.0125] {
        let r = Rk4::new(h)
            .unwrap()
            .initial_response(&osc, &[1.0, 0.0], t_end)
            .unwrap();
        let e = ((r.state(0).last().unwrap() - t_end.cos()).powi(2)
            + (r.state(1).last().unwrap() + t_end.sin()).powi(2))
        .sqrt();
        errors.push(e);
    }
    let o = orders(&errors);
    println!("oscillator errors {errors:?}, log2 ratios {o:?}");
    for r in o {
        assert!((3.8..=4.2).contains(&r), "log2 ratio {r}");
    }
}

/// dx/dt = t^3 (through Dynamics) and dx/dt = u with u(t) = t^3 (through the LTI fast path):
/// RK4 (Simpson's rule here) integrates cubics exactly.
#[test]
fn cubic_is_integrated_exactly() {
    struct Cubic;
    impl Dynamics for Cubic {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, t: f64, _x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = T::from(t * t * t);
        }
    }
    let sim = Rk4::new(0.1).unwrap();
    let r = sim.forced_response(&Cubic, &Zero(0), &[0.0], 3.0).unwrap();
    for (t, x) in r.times().iter().zip(r.state(0)) {
        assert!(
            (x - t.powi(4) / 4.0).abs() < 1e-12 * (1.0 + t.powi(4)),
            "t={t}"
        );
    }
    let integrator = StateSpace::new(
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let r = sim
        .forced_response(&integrator, &|t: f64| t * t * t, &[0.0], 3.0)
        .unwrap();
    assert!((r.output(0).last().unwrap() - 81.0 / 4.0).abs() < 1e-12);
}

#[test]
fn f_is_called_four_times_a_step_and_g_once_a_sample() {
    struct Counting {
        f: Cell<usize>,
        g: Cell<usize>,
        n: usize,
    }
    impl Dynamics for Counting {
        fn n_states(&self) -> usize {
            self.n
        }
        fn n_inputs(&self) -> usize {
            1
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
            self.f.set(self.f.get() + 1);
            for (d, xi) in dx.iter_mut().zip(x) {
                *d = u[0] - *xi;
            }
        }
        fn outputs<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], y: &mut [T]) {
            self.g.set(self.g.get() + 1);
            y.copy_from_slice(x);
        }
    }
    for n in [2, 9] {
        let model = Counting {
            f: Cell::new(0),
            g: Cell::new(0),
            n,
        };
        let sim = Rk4::new(0.01).unwrap();
        let r = sim
            .forced_response(&model, &StepInput::unit(), &vec![0.0; n], 1.0)
            .unwrap();
        // four times a step, and n times (dual numbers, one direction each) at the start for
        // the Jacobian of the step-size check (issue 11)
        assert_eq!(model.f.get(), 4 * 100 + n);
        assert_eq!(model.g.get(), 101);
        assert_eq!(r.n_samples(), 101);
        model.f.set(0);
        model.g.set(0);
        let r = sim
            .run(
                &model,
                &StepInput::unit(),
                &vec![0.0; n],
                1.0,
                Record::every(8),
            )
            .unwrap();
        assert_eq!(model.f.get(), 4 * 100 + n);
        assert_eq!(model.g.get(), r.n_samples());
        assert_eq!(r.n_samples(), 100 / 8 + 2); // 0, 8, ..., 96, and 100
        // the public single step calls f four times too
        model.f.set(0);
        let mut x = vec![0.0; n];
        let mut work = Rk4Work::new(n);
        Rk4::step(&model, 0.0, 0.1, &mut x, &[1.0], &[1.0], &[1.0], &mut work).unwrap();
        assert_eq!(model.f.get(), 4);
        // dx/dt = 1 - x from 0: x(h) = 1 - e^-h to O(h^5)
        assert!((x[0] - (1.0 - (-0.1f64).exp())).abs() < 1e-7);
        assert!(Rk4::step(&model, 0.0, 0.1, &mut x, &[], &[1.0], &[1.0], &mut work).is_err());
    }
}

#[test]
fn grid_lands_exactly_on_t_end_without_drift() {
    for (h, t_end) in [
        (0.1, 0.3),
        (0.7, 2.0),
        (1e-3, 1000.0),
        (0.25, 1.0),
        (1.0, 0.0),
    ] {
        let sim = Rk4::new(h).unwrap();
        let g: Grid = sim.grid(0.0, t_end).unwrap();
        let n = (t_end / h).ceil() as usize;
        assert_eq!(g.n_steps, n);
        assert!(g.dt() <= h);
        assert_eq!(g.time(n), t_end);
        if n > 0 {
            assert_eq!(g.dt(), t_end / n as f64);
        }
    }
    // a quotient a rounding away from an integer is that integer
    assert_eq!(Rk4::new(0.1).unwrap().grid(0.0, 1.1).unwrap().n_steps, 11);
    assert_eq!(
        Rk4::new(0.1).unwrap().grid(0.0, 1.1000001).unwrap().n_steps,
        12
    );
    // a run's recorded times are t_k = k (span / n), the last exactly t_end (a slow lag: the
    // dc motor is unstable under RK4 at h = 0.1, refused since issue 11)
    let lag = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = Rk4::new(0.1).unwrap().step_response(&lag, 0, 0.3).unwrap();
    let dt = 0.3 / 3.0;
    assert_eq!(r.times(), &[0.0, dt, 2.0 * dt, 0.3]);
    let ss = dc_motor();
    let r = Rk4::new(1e-4)
        .unwrap()
        .run(
            &ss,
            &StepInput::unit().on(0, 2),
            &[0.0; 3],
            10.0,
            Record::every(1000),
        )
        .unwrap();
    let dt = 10.0 / 100_000.0;
    for (j, t) in r.times().iter().enumerate() {
        if j + 1 < r.n_samples() {
            assert_eq!(*t, (j * 1000) as f64 * dt);
        }
    }
    assert_eq!(*r.times().last().unwrap(), 10.0);
    // repeated addition would not land there
    let mut acc = 0.0;
    for _ in 0..100_000 {
        acc += dt;
    }
    assert_ne!(acc, 10.0);
}

#[test]
fn bad_step_and_times_are_errors() {
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(Rk4::new(h), Err(Error::InvalidParameter { .. })));
    }
    let sim = Rk4::new(0.1).unwrap();
    let ss0 = dc_motor();
    assert!(matches!(
        sim.run(&ss0, &Zero(2), &[0.0; 3], 1.0, Record::every(0)),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(sim.grid(0.0, -1.0).is_err());
    assert!(sim.grid(0.0, f64::NAN).is_err());
    let ss = dc_motor();
    assert!(sim.step_response(&ss, 0, f64::INFINITY).is_err());
    assert!(matches!(
        sim.step_response(&ss, 2, 1.0),
        Err(Error::IndexOutOfRange {
            index: 2,
            len: 2,
            ..
        })
    ));
}

#[test]
fn dimension_mismatch_is_an_error_before_the_loop() {
    let ss = dc_motor(); // 3 states, 2 inputs
    let calls = Cell::new(0usize);
    let u = FnInputs::new(1, |_t, out: &mut [f64]| {
        calls.set(calls.get() + 1);
        out[0] = 1.0;
    });
    let sim = Rk4::new(1e-3).unwrap();
    let e = sim.forced_response(&ss, &u, &[0.0; 3], 1.0).unwrap_err();
    assert!(matches!(
        e,
        Error::LengthMismatch {
            expected: 2,
            found: 1,
            ..
        }
    ));
    assert_eq!(calls.get(), 0);
    let u2 = FnInputs::new(2, |_t, out: &mut [f64]| {
        calls.set(calls.get() + 1);
        out.fill(1.0);
    });
    let e = sim.forced_response(&ss, &u2, &[0.0; 2], 1.0).unwrap_err();
    assert!(e.to_string().contains("x0"), "{e}");
    let e = sim
        .forced_response(&AsDynamics(&ss), &u2, &[0.0; 4], 1.0)
        .unwrap_err();
    assert!(matches!(e, Error::LengthMismatch { .. }));
    let e = sim
        .forced_response(&ss, &u2, &[0.0, f64::NAN, 0.0], 1.0)
        .unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 1, .. }));
    assert_eq!(calls.get(), 0);
}

#[test]
fn divergence_is_an_error_naming_time_and_step() {
    // dx/dt = 100 x, h = 0.01: each step multiplies by q = 1 + 1 + 1/2 + 1/6 + 1/24, so x
    // overflows at the first k with q^k > f64::MAX
    let q: f64 = 1.0 + 1.0 + 0.5 + 1.0 / 6.0 + 1.0 / 24.0;
    let first_inf = (f64::MAX.ln() / q.ln()).ceil() as usize;
    for n in [1usize, 6] {
        let ss = StateSpace::new(
            DMatrix::identity(n, n) * 100.0,
            DMatrix::zeros(n, 1),
            DMatrix::from_element(1, n, 1.0),
            DMatrix::zeros(1, 1),
        )
        .unwrap();
        let sim = Rk4::new(0.01).unwrap();
        let e = sim.initial_response(&ss, &vec![1.0; n], 100.0).unwrap_err();
        match e {
            Error::Diverged { time, step, state } => {
                assert!(step.abs_diff(first_inf) <= 1, "step {step} vs {first_inf}");
                assert_eq!(time, sim.grid(0.0, 100.0).unwrap().time(step));
                assert_eq!(state, 0);
            }
            other => panic!("{other:?}"),
        }
    }
    // dx/dt = x^2 from 1 blows up at t = 1
    struct Blow;
    impl Dynamics for Blow {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = x[0] * x[0];
        }
    }
    match Rk4::new(1e-3)
        .unwrap()
        .forced_response(&Blow, &Zero(0), &[1.0], 5.0)
    {
        Err(Error::Diverged { time, .. }) => assert!((1.0..1.1).contains(&time), "t = {time}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn finite_states_whose_sum_overflows_are_not_a_divergence() {
    // the quick finiteness test sums a step's states (a sum of finite states beyond f64::MAX
    // is a false alarm the exact test dismisses): x0 = [1e308, 1.5e308] decaying as e^{-t/2},
    // the sum above f64::MAX for the first ~66 of 200 steps; every way to keep the samples
    // gives RK4's closed form x_k = x0 q^k (decoupled states, q the step's Taylor factor)
    let ss = StateSpace::new(
        DMatrix::from_diagonal_element(2, 2, -0.5),
        DMatrix::zeros(2, 1),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let (h, x0) = (0.01, [1e308, 1.5e308]);
    let sim = Rk4::new(h).unwrap();
    let mut streamed = Vec::new();
    sim.run(
        &ss,
        &Zero(1),
        &x0,
        2.0,
        Record::all().stream(|t, x, y| streamed.push((t, x.to_vec(), y[0]))),
    )
    .unwrap();
    let stored = sim.run(&ss, &Zero(1), &x0, 2.0, Record::all()).unwrap();
    let decimated = sim.run(&ss, &Zero(1), &x0, 2.0, Record::every(7)).unwrap();
    let z: f64 = -0.5 * h;
    let q = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
    assert_eq!(streamed.len(), 201);
    assert_eq!(stored.n_samples(), 201);
    for (k, (t, x, y)) in streamed.iter().enumerate() {
        for (i, xi) in x.iter().enumerate() {
            let want = x0[i] * q.powi(k as i32);
            assert!(
                (xi - want).abs() <= 1e-13 * want,
                "step {k} state {i}: {xi} vs {want}"
            );
            assert_eq!(
                *xi,
                stored.state(i)[k],
                "step {k} state {i}: stream vs response"
            );
        }
        assert_eq!(*y, x[0]);
        assert_eq!(*t, stored.times()[k]);
    }
    for (j, t) in decimated.times().iter().enumerate() {
        let k = (7 * j).min(200);
        assert_eq!(*t, stored.times()[k]);
        for i in 0..2 {
            assert_eq!(
                decimated.state(i)[j],
                stored.state(i)[k],
                "sample {k} state {i}"
            );
        }
    }
}

#[test]
fn a_stream_sees_no_sample_past_the_divergence_and_every_path_names_the_same_step() {
    // dx/dt = 100 x (h = 0.01, RK4 multiplies by q = 2.708.. a step; the exact hold by e):
    // a stream (checked every step, before its sample) and a response (checked every few
    // steps, replayed exactly on failure) fail at the same step, and the stream's last sample
    // is the step before it, finite
    let ss = StateSpace::new(
        DMatrix::from_element(1, 1, 100.0),
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let (rk4, zoh) = (Rk4::new(0.01).unwrap(), Zoh::new(0.01).unwrap());
    let first_inf_zoh = f64::MAX.ln().ceil() as usize; // e^k > f64::MAX from k = 710
    let step_of = |e: Error| match e {
        Error::Diverged { step, .. } => step,
        other => panic!("{other:?}"),
    };
    let mut last = (0usize, 0.0f64);
    let mut seen = 0usize;
    let mut on_sample = |_t: f64, x: &[f64], _y: &[f64]| {
        assert!(x[0].is_finite(), "a non-finite sample reached the stream");
        last = (seen, x[0]);
        seen += 1;
    };
    let streamed = step_of(
        rk4.run(
            &ss,
            &Zero(1),
            &[1.0],
            100.0,
            Record::all().stream(&mut on_sample),
        )
        .unwrap_err(),
    );
    let stored = step_of(rk4.initial_response(&ss, &[1.0], 100.0).unwrap_err());
    assert_eq!(streamed, stored);
    assert_eq!(
        last.0 + 1,
        streamed,
        "the stream ends at the step before the divergence"
    );
    let (mut seen_zoh, mut finite) = (0usize, true);
    let zoh_streamed = step_of(
        zoh.run(
            &ss,
            &Zero(1),
            &[1.0],
            100.0,
            Record::all().stream(|_, x, _| {
                finite &= x[0].is_finite();
                seen_zoh += 1;
            }),
        )
        .unwrap_err(),
    );
    let zoh_stored = step_of(zoh.initial_response(&ss, &[1.0], 100.0).unwrap_err());
    assert!(finite, "a non-finite sample reached the stream");
    assert_eq!(zoh_streamed, zoh_stored);
    assert_eq!(seen_zoh, zoh_streamed);
    // the rounded products of e may overflow one step either side of the exact count
    assert!(
        zoh_stored.abs_diff(first_inf_zoh) <= 1,
        "{zoh_stored} vs {first_inf_zoh}"
    );
}

#[test]
fn impulse_is_the_exact_state_jump() {
    let mut rng = Rng::new(3);
    let ss = random_stable(&mut rng, 3, 2, 2, 0.5);
    let r = Rk4::new(1e-3)
        .unwrap()
        .impulse_response(&ss, 1, 4.0)
        .unwrap();
    // y(t) = C e^{At} B e1: x(0+) = B e1, free response, via the matrix exponential
    let b1: Vec<f64> = ss.b().column(1).iter().copied().collect();
    for k in [0usize, 500, 2000, 4000] {
        let t = r.times()[k];
        let x = exact_constant_input(&ss, &b1, &[0.0, 0.0], t);
        let y = ss.c() * x;
        for i in 0..2 {
            assert!((r.output(i)[k] - y[i]).abs() < 1e-10, "t={t} output {i}");
        }
    }
}

#[test]
fn decimation_and_observer_see_the_same_samples() {
    let mut rng = Rng::new(9);
    for &(n, m, p) in &[(3, 1, 2), (9, 2, 2)] {
        let ss = random_stable(&mut rng, n, m, p, 0.5);
        let sim = Rk4::new(1e-3).unwrap();
        let full = sim.step_response(&ss, 0, 1.0).unwrap();
        let u = StepInput::unit().on(0, m);
        let zeros = vec![0.0; n];
        let dec = sim.run(&ss, &u, &zeros, 1.0, Record::every(7)).unwrap();
        let mut idx: Vec<usize> = (0..=1000).step_by(7).collect();
        idx.push(1000);
        assert_eq!(dec.n_samples(), idx.len());
        for (j, &k) in idx.iter().enumerate() {
            assert_eq!(dec.times()[j], full.times()[k]);
            for i in 0..n {
                assert_eq!(dec.state(i)[j], full.state(i)[k]);
            }
            for i in 0..p {
                assert_eq!(dec.output(i)[j], full.output(i)[k]);
            }
        }
        let mut seen = Vec::new();
        sim.run(
            &ss,
            &u,
            &zeros,
            1.0,
            Record::every(7).stream(|t, x, y| seen.push((t, x.to_vec(), y.to_vec()))),
        )
        .unwrap();
        assert_eq!(seen.len(), dec.n_samples());
        for (j, (t, x, y)) in seen.iter().enumerate() {
            assert_eq!(*t, dec.times()[j]);
            assert_eq!(x[n - 1], dec.state(n - 1)[j]);
            assert_eq!(y[0], dec.output(0)[j]);
        }
        let mut count = 0;
        sim.run(
            &AsDynamics(&ss),
            &u,
            &zeros,
            1.0,
            Record::every(7).stream(|_, _, _| count += 1),
        )
        .unwrap();
        assert_eq!(count, dec.n_samples());
    }
}

#[test]
fn csv_round_trips() {
    let ss = dc_motor();
    let r = Rk4::new(1e-4).unwrap().step_response(&ss, 0, 2e-3).unwrap();
    let mut out = Vec::new();
    r.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x0,x1,x2,y0,y1,y2");
    for (k, line) in lines.enumerate() {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(v[0], r.times()[k]);
        assert_eq!(v[2], r.state(1)[k]);
        assert_eq!(v[6], r.output(2)[k]);
    }
}

/// The chapter's integrator property (SPEC 5.1): a constant voltage makes the angle grow
/// linearly after the transient, with slope = the speed's dc gain
/// Ki / (Kb Ki + Ra Bm) (from (4-209) without the integrator) times the voltage.
#[test]
fn dc_motor_is_an_integrator() {
    let ss = dc_motor();
    let DcMotorParams { ra, ki, kb, bm, .. } = MOTOR;
    let ea = 6.0;
    let u = (move |_t: f64| ea, Zero(1));
    let r = Rk4::new(1e-5)
        .unwrap()
        .forced_response(&ss, &u, &[0.0; 3], 0.1)
        .unwrap();
    let speed_gain = ki / (kb * ki + ra * bm);
    let (theta, t) = (r.state(2), r.times());
    let (k1, k2) = (8000, 10_000); // 0.08 s and 0.1 s, transient (~1/500 s) long gone
    let slope = (theta[k2] - theta[k1]) / (t[k2] - t[k1]);
    assert!(
        (slope / (ea * speed_gain) - 1.0).abs() < 1e-9,
        "slope {slope}"
    );
    assert!((r.state(1)[k2] / (ea * speed_gain) - 1.0).abs() < 1e-9);
    // and the angle keeps growing: no steady state
    assert!(theta[k2] > theta[k1] + 0.019 * ea * speed_gain);
}

#[test]
fn static_gains_and_models_without_inputs() {
    let sim = Rk4::new(0.1).unwrap();
    // y = D u, no states
    let gain = StateSpace::from_gain(DMatrix::from_row_slice(2, 1, &[2.0, -3.0])).unwrap();
    let r = sim.step_response(&gain, 0, 1.0).unwrap();
    assert_eq!(r.n_states(), 0);
    assert!(r.output(0).iter().all(|&y| y == 2.0));
    assert!(r.output(1).iter().all(|&y| y == -3.0));
    // no inputs: dx/dt = -x (general kernel), exact e^-t to RK4 accuracy
    let free = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::zeros(1, 0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 0),
    )
    .unwrap();
    let r = sim.initial_response(&free, &[1.0], 2.0).unwrap();
    assert!((r.output(0).last().unwrap() - (-2.0f64).exp()).abs() < 1e-5);
    assert!(sim.step_response(&free, 0, 1.0).is_err());
    // no outputs
    let silent = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(0, 1),
    )
    .unwrap();
    let r = sim.step_response(&silent, 0, 1.0).unwrap();
    assert_eq!(r.n_outputs(), 0);
    assert!(r.output(0).is_empty());
    assert!(r.step_info().is_err());
    assert!((r.state(0).last().unwrap() - (1.0 - (-1.0f64).exp())).abs() < 1e-5);
}

/// Stepping by hand with the public step on the run's grid reproduces a run bit for bit, and
/// the step differentiates with dual numbers: d x(h) / d x0 of dx/dt = -x is the Taylor
/// polynomial of e^-h.
#[test]
fn public_step_reproduces_a_run_and_differentiates() {
    let pendulum = Pendulum::default();
    let sim = Rk4::new(0.01).unwrap();
    let u = |t: f64| (3.0 * t).cos();
    let r = sim
        .forced_response(&pendulum, &u, &[0.3, 0.0], 1.0)
        .unwrap();
    let g = sim.grid(0.0, 1.0).unwrap();
    let mut x = [0.3, 0.0];
    let mut work = Rk4Work::new(2);
    for k in 0..g.n_steps {
        let t = g.time(k);
        let (t1, h) = (g.time(k + 1), g.dt());
        Rk4::step(
            &pendulum,
            t,
            h,
            &mut x,
            &[u(t)],
            &[u(t + 0.5 * h)],
            &[u(t1)],
            &mut work,
        )
        .unwrap();
        assert_eq!(x[0], r.state(0)[k + 1], "step {k}");
        assert_eq!(x[1], r.state(1)[k + 1], "step {k}");
    }
    use num_dual::Dual64;
    let decay = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let mut xd = [Dual64::from(1.0).derivative()];
    let zero = [Dual64::from(0.0)];
    let mut wd = Rk4Work::<Dual64>::new(1);
    let h: f64 = 0.1;
    Rk4::step(
        &AsDynamics(&decay),
        0.0,
        h,
        &mut xd,
        &zero,
        &zero,
        &zero,
        &mut wd,
    )
    .unwrap();
    let taylor = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
    assert!((xd[0].eps - taylor).abs() < 1e-15);
    assert!((xd[0].re - taylor).abs() < 1e-15);
}
