//! Exactness of the AD Jacobians: against the chapter's closed forms (1e-14 relative), against
//! central differences (within the difference formula's own error bound, by proptest), against
//! a one-sided 1e-6 step (python-control's default, off by about 1e-6 / x01 on the maglev), and
//! linearising a `StateSpace` returns it unchanged.
use dynsys::linearize::{central_difference_step, check_jacobians, linearize, linearize_numeric};
use dynsys::models::maglev::Maglev;
use dynsys::models::nonlinear_examples::{InverseSquareSystem, QuadraticSystem};
use dynsys::models::saturation::{SaturationParams, SaturationSystem};
use dynsys::prelude::*;
use dynsys::sim::AsDynamics;

use crate::common::nl_models::*;
use num_dual::Dual3_64;
use proptest::prelude::*;

/// Worst relative error of the AD Jacobians against the closed forms, over a grid of points.
#[test]
fn ad_matches_closed_forms_to_1e_14() {
    let mut worst: f64 = 0.0;
    let mut note = String::new();
    let mut track = |what: String, got: f64, want: f64| {
        let r = rel(got, want);
        if r > worst {
            worst = r;
            note = what;
        }
    };
    let sat = SaturationSystem::new(SaturationParams { k: 3.0 }).unwrap();
    for x1 in [-2.0, -0.3, 0.0, 0.01, 0.5, 1.7] {
        let lin = linearize(&sat, &[x1, 1.0], &[]).unwrap();
        track(
            format!("saturation a, x01 = {x1}"),
            lin.a()[(1, 0)],
            3.0 * (-3.0 * f64::abs(x1)).exp(),
        );
    }
    let p = pendulum();
    for th in [0.0, 0.2, 1.5, 3.0, std::f64::consts::PI, -2.0] {
        let lin = linearize(&p, &[th, 0.0], &[0.0]).unwrap();
        track(
            format!("pendulum a, theta = {th}"),
            lin.a()[(1, 0)],
            -p.params().g / p.params().l * th.cos(),
        );
    }
    for (x1, x2) in [(1.0, 2.0), (-3.0, -0.7), (0.0, 1e-3)] {
        let lin = linearize(&QuadraticSystem, &[x1, x2], &[0.0]).unwrap();
        track(format!("(4-230) 2 x2 at {x2}"), lin.a()[(0, 1)], 2.0 * x2);
    }
    for x2 in [1.0, 0.5, -2.0, 3.3] {
        let lin = linearize(&InverseSquareSystem, &[0.4, x2], &[0.7]).unwrap();
        track(
            format!("4-9-3 2/x2^3 at {x2}"),
            lin.a()[(0, 1)],
            2.0 / (x2 * x2 * x2),
        );
        track("4-9-3 u0".into(), lin.a()[(1, 0)], 0.7);
        track("4-9-3 x01".into(), lin.b()[(1, 0)], 0.4);
    }
    let ball = Maglev::default();
    for x01 in [0.004, 0.01, 0.03] {
        let (x3, e) = (0.8 * i0(&ball, x01), 2.0);
        let lin = linearize(&ball, &[x01, 0.1, x3], &[e]).unwrap();
        track(
            format!("maglev A21 at {x01}"),
            lin.a()[(1, 0)],
            x3 * x3 / (ball.params().m * x01 * x01),
        );
        track(
            format!("maglev A23 at {x01}"),
            lin.a()[(1, 2)],
            -2.0 * x3 / (ball.params().m * x01),
        );
        track(
            "maglev A33".into(),
            lin.a()[(2, 2)],
            -ball.params().r / ball.params().l,
        );
        track("maglev B3".into(), lin.b()[(2, 0)], 1.0 / ball.params().l);
    }
    println!("worst AD-vs-closed-form relative error: {worst:e} ({note})");
    assert!(worst <= 1e-14, "worst {worst:e} at {note}");
}

#[test]
fn one_sided_1e_6_step_is_off_by_about_eps_over_x01_on_the_maglev() {
    // python-control's linearize: A[:, j] = (f(x0 + 1e-6 e_j) - f(x0)) / 1e-6. For
    // A21 = ∂/∂x1 (g - x3^2/(M x1)) the leading error is eps f''/2, relative eps / x01.
    let ball = Maglev::default();
    for x01 in [0.01, 0.02] {
        let x0 = [x01, 0.0, i0(&ball, x01)];
        let u0 = [ball.params().r * i0(&ball, x01)];
        let exact = linearize(&ball, &x0, &u0).unwrap().a()[(1, 0)];
        let eps = 1e-6;
        let mut f0 = [0.0; 3];
        let mut f1 = [0.0; 3];
        ball.derivatives(0.0, &x0, &u0, &mut f0);
        ball.derivatives(0.0, &[x01 + eps, 0.0, x0[2]], &u0, &mut f1);
        let one_sided = (f1[1] - f0[1]) / eps;
        let r1 = rel(one_sided, exact);
        println!("maglev x01 = {x01}: one-sided 1e-6 relative error {r1:e}");
        assert!(
            (r1 / (eps / x01) - 1.0).abs() < 0.02,
            "one-sided error {r1:e}"
        );
        assert!(rel(exact, ball.params().g / x01) < 1e-14);
        // the central difference with the relative step is far better
        let check = check_jacobians(&ball, &x0, &u0).unwrap();
        let w = check.worst.unwrap();
        println!(
            "maglev x01 = {x01}: central-difference worst scaled error {:e}",
            w.scaled_error()
        );
        assert!(w.scaled_error() < 1e-6);
    }
}

#[test]
fn linearising_a_state_space_returns_it_unchanged() {
    use nalgebra::dmatrix;
    let sys = StateSpace::new(
        dmatrix![-1.0, 2.5, 0.0; 0.1, -3.0, 1.0; 7.0, 0.0, -0.5],
        dmatrix![1.0, 0.0; 0.0, -2.0; 0.3, 0.4],
        dmatrix![1.0, 0.0, 2.0; 0.0, -1.0, 0.0],
        dmatrix![0.0, 0.5; 1.5, 0.0],
    )
    .unwrap();
    for (x0, u0) in [
        ([0.0, 0.0, 0.0], [0.0, 0.0]),
        ([1.0, -2.0, 3.0], [0.5, 9.0]),
    ] {
        let lin = linearize(&AsDynamics(&sys), &x0, &u0).unwrap();
        assert_eq!(lin.state_space(), &sys);
    }
}

/// Directional third derivative ∂³f_i/∂v_j³ at the point, by a third-order dual.
fn third_derivatives<D: Dynamics>(model: &D, x: &[f64], u: &[f64], j: usize) -> Vec<f64> {
    let n = model.n_states();
    let mut xd: Vec<Dual3_64> = x.iter().map(|&v| Dual3_64::new(v, 0.0, 0.0, 0.0)).collect();
    let mut ud: Vec<Dual3_64> = u.iter().map(|&v| Dual3_64::new(v, 0.0, 0.0, 0.0)).collect();
    if j < n {
        xd[j].v1 = 1.0;
    } else {
        ud[j - n].v1 = 1.0;
    }
    let mut f = vec![Dual3_64::new(0.0, 0.0, 0.0, 0.0); n];
    model.derivatives(0.0, &xd, &ud, &mut f);
    f.iter().map(|v| v.v3).collect()
}

/// AD and central differences agree within the central difference's error bound:
/// truncation h²/6 |f'''| (doubled, for f''' varying over [v − h, v + h]) plus rounding
/// 16 ε S / h, with S the size of the terms f is computed from.
fn assert_within_fd_bound<D: Dynamics>(model: &D, x: &[f64], u: &[f64], scale: &[f64]) {
    let check = check_jacobians(model, x, u).unwrap();
    let n = model.n_states();
    let f0 = check.exact.drift().to_vec();
    for j in 0..n + u.len() {
        let v = if j < n { x[j] } else { u[j - n] };
        let h = central_difference_step(v);
        let h_eff = ((v + h) - (v - h)) / 2.0;
        let d3 = third_derivatives(model, x, u, j);
        for i in 0..n {
            let (ad, fd) = if j < n {
                (check.exact.a()[(i, j)], check.numeric_a[(i, j)])
            } else {
                (check.exact.b()[(i, j - n)], check.numeric_b[(i, j - n)])
            };
            let trunc = 2.0 * h_eff * h_eff / 6.0 * d3[i].abs();
            let round = 16.0 * f64::EPSILON * (1.0 + f0[i].abs() + scale[i]) / h_eff
                + 4.0 * f64::EPSILON * ad.abs();
            let bound = trunc + round;
            assert!(
                (ad - fd).abs() <= bound,
                "entry ({i}, {j}) at x = {x:?}, u = {u:?}: AD {ad:e}, FD {fd:e}, diff {:e} > bound {bound:e}",
                (ad - fd).abs()
            );
        }
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn pendulum_ad_vs_fd(th in -7.0..7.0f64, w in -5.0..5.0f64, u in -3.0..3.0f64) {
        let p = pendulum();
        assert_within_fd_bound(&p, &[th, w], &[u], &[0.0, p.params().g / p.params().l + u.abs()]);
    }

    #[test]
    fn example_4_230_ad_vs_fd(x1 in -10.0..10.0f64, x2 in -10.0..10.0f64, r in -10.0..10.0f64) {
        assert_within_fd_bound(&QuadraticSystem, &[x1, x2], &[r], &[x1.abs() + x2 * x2, x1.abs() + r.abs()]);
    }

    #[test]
    fn maglev_ad_vs_fd(x1 in 0.003..0.05f64, x2 in -1.0..1.0f64, x3 in 0.01..0.5f64, e in 0.0..10.0f64) {
        let b = Maglev::default();
        let s2 = b.params().g + x3 * x3 / (b.params().m * x1);
        let s3 = (e + b.params().r * x3) / b.params().l;
        assert_within_fd_bound(&b, &[x1, x2, x3], &[e], &[0.0, s2, s3]);
    }

    #[test]
    fn saturation_ad_vs_fd(x1 in 0.01..5.0f64, neg in any::<bool>(), x2 in -2.0..2.0f64, k in 0.2..5.0f64) {
        // away from the kink at 0, where the second derivative jumps
        let x1 = if neg { -x1 } else { x1 };
        assert_within_fd_bound(&SaturationSystem::new(SaturationParams { k }).unwrap(), &[x1, x2], &[], &[0.0, 1.0]);
    }

    #[test]
    fn ex493_ad_vs_fd(x1 in -2.0..2.0f64, x2 in 0.3..3.0f64, neg in any::<bool>(), u in -2.0..2.0f64) {
        let x2 = if neg { -x2 } else { x2 };
        assert_within_fd_bound(&InverseSquareSystem, &[x1, x2], &[u], &[0.0, 0.0]);
    }

    #[test]
    fn closure_fd_equals_model_fd(th in -4.0..4.0f64, w in -3.0..3.0f64) {
        // linearize_numeric on a plain closure gives the check's numeric Jacobian exactly
        let p = pendulum();
        let f = |x: &[f64], u: &[f64], dx: &mut [f64]| p.derivatives(0.0, x, u, dx);
        let num = linearize_numeric(f, &[th, w], &[0.0]).unwrap();
        let check = check_jacobians(&p, &[th, w], &[0.0]).unwrap();
        prop_assert_eq!(num.a(), &check.numeric_a);
        prop_assert_eq!(num.b(), &check.numeric_b);
    }
}

#[test]
fn fd_figures() {
    // the numbers behind the report: worst scaled AD-vs-FD mismatch on each chapter model
    let p = pendulum();
    let ball = Maglev::default();
    let cases: Vec<(&str, f64)> = vec![
        (
            "pendulum theta = 1",
            check_jacobians(&p, &[1.0, 0.5], &[0.0])
                .unwrap()
                .max_scaled_error(),
        ),
        (
            "(4-230) at (1, 2)",
            check_jacobians(&QuadraticSystem, &[1.0, 2.0], &[0.0])
                .unwrap()
                .max_scaled_error(),
        ),
        (
            "saturation x01 = 0.5",
            check_jacobians(
                &SaturationSystem::new(SaturationParams { k: 2.0 }).unwrap(),
                &[0.5, 0.0],
                &[],
            )
            .unwrap()
            .max_scaled_error(),
        ),
        (
            "4-9-3 at (1, 1)",
            check_jacobians(&InverseSquareSystem, &[1.0, 1.0], &[0.0])
                .unwrap()
                .max_scaled_error(),
        ),
        (
            "maglev x01 = 0.01",
            check_jacobians(
                &ball,
                &[0.01, 0.0, i0(&ball, 0.01)],
                &[ball.params().r * i0(&ball, 0.01)],
            )
            .unwrap()
            .max_scaled_error(),
        ),
    ];
    for (name, e) in &cases {
        println!("AD vs central differences, {name}: worst scaled error {e:e}");
        assert!(*e < 1e-6, "{name}: {e:e}");
    }
}

/// The pendulum with the bob's horizontal position y = l sin θ as its output: a variant of
/// `dynsys::models::pendulum::Pendulum` (whose outputs are its states), kept here because the
/// test needs a nonlinear output map.
struct PendulumBob {
    g: f64,
    l: f64,
}

impl Dynamics for PendulumBob {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
        dx[0] = x[1];
        dx[1] = -(x[0].sin() * (self.g / self.l));
    }
    fn outputs<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], y: &mut [T]) {
        y[0] = x[0].sin() * self.l;
    }
}

#[test]
fn output_jacobians_come_from_the_models_outputs() {
    // C* = [l cos θ0, 0], D* has no columns, y0 = l sin θ0
    let m = PendulumBob { g: 9.81, l: 0.7 };
    for th in [0.0, 0.4, 2.0] {
        let lin = linearize(&m, &[th, 0.1], &[]).unwrap();
        assert_eq!((lin.c().nrows(), lin.c().ncols()), (1, 2));
        assert!((lin.c()[(0, 0)] - 0.7 * f64::cos(th)).abs() < 1e-15);
        assert_eq!(lin.c()[(0, 1)], 0.0);
        assert_eq!(lin.d().shape(), (1, 0));
        assert_eq!(lin.operating_output(), &[0.7 * f64::sin(th)]);
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::MEDIUM))]

    #[test]
    fn any_state_space_is_its_own_linearisation(
        entries in proptest::collection::vec(-5.0..5.0f64, 9 + 6 + 6 + 4),
        x in proptest::collection::vec(-10.0..10.0f64, 3),
        u in proptest::collection::vec(-10.0..10.0f64, 2),
    ) {
        let a = DMatrix::from_row_slice(3, 3, &entries[0..9]);
        let b = DMatrix::from_row_slice(3, 2, &entries[9..15]);
        let c = DMatrix::from_row_slice(2, 3, &entries[15..21]);
        let d = DMatrix::from_row_slice(2, 2, &entries[21..25]);
        let sys = StateSpace::new(a, b, c, d).unwrap();
        let lin = linearize(&AsDynamics(&sys), &x, &u).unwrap();
        prop_assert_eq!(lin.state_space(), &sys);
    }
}
