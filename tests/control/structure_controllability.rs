//! Controllability and observability: ctrb/obsv against their definition and the chapter's
//! models, the staircase against models built with a known uncontrollable part (hidden by a
//! random orthogonal change of coordinates), and the PBH test per mode.

use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::models::maglev::Maglev;
use dynsys::prelude::*;
use dynsys::structure::{
    controllable_staircase, controllable_staircase_with, ctrb, numerical_rank, numerical_rank_with,
    obsv, pbh,
};
use nalgebra::dmatrix;

/// A seeded orthogonal matrix (QR of a pseudo-random one), to hide structure.
fn orthogonal(n: usize, seed: u64) -> DMatrix<f64> {
    let mut s = seed;
    let m = DMatrix::from_fn(n, n, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    });
    m.qr().q()
}

#[test]
fn ctrb_obsv_of_the_dc_motor() {
    // (4-208), SI units of a small motor: controllable from the voltage, observable from the
    // angle; the speed alone does not see the angle (an integrator of it)
    let motor = DcMotor::new(DcMotorParams::default())
        .unwrap()
        .state_space();
    let (a, b) = (motor.a(), motor.b().columns(0, 1).into_owned());
    let c = ctrb(a, &b).unwrap();
    assert_eq!(c.shape(), (3, 3));
    assert_eq!(c.column(1), (a * &b).column(0));
    assert_eq!(c.column(2), (a * a * &b).column(0));
    assert_eq!(numerical_rank(&c).unwrap().rank, 3);
    let angle = dmatrix![0.0, 0.0, 1.0];
    let speed = dmatrix![0.0, 1.0, 0.0];
    assert_eq!(numerical_rank(&obsv(a, &angle).unwrap()).unwrap().rank, 3);
    assert_eq!(numerical_rank(&obsv(a, &speed).unwrap()).unwrap().rank, 2);
    let o = obsv(a, &speed).unwrap();
    assert_eq!(o.row(1), (&speed * a).row(0));
    let from_speed = StateSpace::new(a.clone(), b.clone(), speed, dmatrix![0.0]).unwrap();
    assert!(from_speed.is_controllable().unwrap());
    assert!(!from_speed.is_observable().unwrap());
    let hidden = from_speed.unobservable_modes().unwrap();
    assert_eq!(hidden.len(), 1);
    assert!(
        hidden[0].norm() < 1e-9,
        "the angle's integrator: {}",
        hidden[0]
    );
    assert!(!from_speed.is_detectable().unwrap());
}

#[test]
fn maglev_is_controllable_and_its_position_is_observable() {
    // (4-285), (4-286): the current drives the ball; measuring only the current sees nothing
    // of the ball (the coil equation does not depend on y)
    let ball = Maglev::default().linearized_at(0.01).unwrap();
    assert!(ball.is_controllable().unwrap());
    let position = ball.select_outputs(&[0]).unwrap();
    assert!(position.is_observable().unwrap());
    let current = ball.select_outputs(&[2]).unwrap();
    let mut hidden = current.unobservable_modes().unwrap();
    hidden.sort_by(|x, y| x.re.total_cmp(&y.re));
    let w = (9.80665f64 / 0.01).sqrt();
    assert_eq!(hidden.len(), 2);
    assert!((hidden[0].re + w).abs() < 1e-9 * w && (hidden[1].re - w).abs() < 1e-9 * w);
    assert!(!current.is_detectable().unwrap());
    assert!(current.is_stabilizable().unwrap());
}

#[test]
fn staircase_finds_a_hidden_uncontrollable_part() {
    // [[Ac, A12], [0, Au]], [[Bc], [0]] with Au's modes {−3, 0.5 ± 2j}, then z = Qᵀ x for a
    // random orthogonal Q: the staircase must recover 3 controllable states and those modes
    for (seed, m) in [(1u64, 1usize), (7, 2)] {
        let n = 6;
        let mut a = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        a.view_mut((3, 0), (3, 3)).fill(0.0);
        a.view_mut((3, 3), (3, 3))
            .copy_from(&dmatrix![-3.0, 0.0, 0.0; 0.0, 0.5, 2.0; 0.0, -2.0, 0.5]);
        let mut b = DMatrix::from_fn(n, m, |i, j| 1.0 + i as f64 - j as f64);
        b.rows_mut(3, 3).fill(0.0);
        let q = orthogonal(n, seed);
        let (a, b) = (q.transpose() * &a * &q, q.transpose() * &b);
        let st = controllable_staircase(&a, &b).unwrap();
        assert_eq!(st.n_controllable, 3, "seed {seed}");
        assert_eq!(st.steps.iter().sum::<usize>(), 3);
        let modes = st.uncontrollable_modes().unwrap();
        let want = [
            Complex64::new(-3.0, 0.0),
            Complex64::new(0.5, -2.0),
            Complex64::new(0.5, 2.0),
        ];
        for (p, w) in modes.iter().zip(want) {
            assert!((p - w).norm() < 1e-12, "{p} vs {w}");
        }
        // the transformation is orthogonal and the form is exact
        let t = &st.transform;
        assert!((t.transpose() * t - DMatrix::identity(n, n)).norm() < 1e-14);
        assert!((t.transpose() * &a * t - &st.a).norm() < 1e-13 * a.norm());
        assert!(st.a.view((3, 0), (3, 3)).iter().all(|&v| v == 0.0));
        assert!(st.b.rows(3, 3).iter().all(|&v| v == 0.0));
        let (ac, bc) = st.controllable();
        let sub = StateSpace::new(
            ac,
            bc.clone(),
            DMatrix::zeros(1, 3),
            DMatrix::zeros(1, bc.ncols()),
        )
        .unwrap();
        assert!(sub.is_controllable().unwrap());
        // a looser relative tolerance keeps the structure; a huge one declares all uncontrollable
        assert_eq!(
            controllable_staircase_with(&a, &b, 1e-8)
                .unwrap()
                .n_controllable,
            3
        );
        assert_eq!(
            controllable_staircase_with(&a, &b, 10.0)
                .unwrap()
                .n_controllable,
            0
        );
    }
}

#[test]
fn pbh_agrees_with_the_staircase_mode_by_mode() {
    // G1 = 1/(s+1) and G2 = 1/(s+2) in parallel, driven by one input, seen by the sum, plus an
    // extra state at −5 that nothing drives and a state at −4 nobody sees
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[
        -1.0, -2.0, -5.0, -4.0,
    ]));
    let b = dmatrix![1.0; 1.0; 0.0; 1.0];
    let c = dmatrix![1.0, 1.0, 1.0, 0.0];
    let q = orthogonal(4, 3);
    let sys = StateSpace::new(
        q.transpose() * &a * &q,
        q.transpose() * &b,
        &c * &q,
        dmatrix![0.0],
    )
    .unwrap();
    let modes = pbh(&sys).unwrap();
    assert_eq!(modes.len(), 4);
    for m in &modes {
        let p = m.pole.re;
        assert_eq!(m.controllable, (p + 5.0).abs() > 1e-6, "{m:?}");
        assert_eq!(m.observable, (p + 4.0).abs() > 1e-6, "{m:?}");
        if m.controllable {
            assert!(m.controllability_margin > 1e-3);
        } else {
            assert!(m.controllability_margin < 1e-14);
        }
    }
    let unc = sys.uncontrollable_modes().unwrap();
    let uno = sys.unobservable_modes().unwrap();
    assert!(unc.len() == 1 && (unc[0].re + 5.0).abs() < 1e-12);
    assert!(uno.len() == 1 && (uno[0].re + 4.0).abs() < 1e-12);
}

#[test]
fn numerical_rank_tolerances() {
    let m = dmatrix![1.0, 0.0; 0.0, 1e-17];
    let r = numerical_rank(&m).unwrap();
    assert_eq!(r.rank, 1);
    assert_eq!(r.tolerance, 2.0 * f64::EPSILON);
    assert_eq!(numerical_rank_with(&m, 1e-18).unwrap().rank, 2);
    assert_eq!(numerical_rank(&DMatrix::zeros(2, 3)).unwrap().rank, 0);
    assert!(numerical_rank_with(&m, -1.0).is_err());
}

#[test]
fn bad_input_is_an_error() {
    let e = ctrb(&dmatrix![1.0, 0.0], &dmatrix![1.0]).unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { .. }) && e.to_string().contains("A"),
        "{e}"
    );
    let e = ctrb(&dmatrix![1.0], &dmatrix![1.0; 2.0]).unwrap_err();
    assert!(e.to_string().contains("B"), "{e}");
    let e = obsv(&dmatrix![1.0], &dmatrix![f64::INFINITY]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    let e = numerical_rank(&dmatrix![f64::NAN]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    // no inputs: nothing is controllable; no states: trivially controllable
    let st =
        controllable_staircase(&dmatrix![-1.0, 0.0; 0.0, -2.0], &DMatrix::zeros(2, 0)).unwrap();
    assert_eq!(st.n_controllable, 0);
    let empty = StateSpace::from_gain(dmatrix![2.0]).unwrap();
    assert!(empty.is_controllable().unwrap() && pbh(&empty).unwrap().is_empty());
}
