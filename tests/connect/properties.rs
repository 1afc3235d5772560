//! Series, parallel and feedback built by `connect` from named signals equal the LTI core's
//! direct methods (`StateSpace::series`, `parallel`, `feedback_with_sign`) on random MIMO
//! blocks, compared by frequency response.

use dynsys::prelude::*;
use dynsys::tf::FeedbackSign;
use proptest::prelude::*;

fn random_ss(n: usize, m: usize, p: usize, v: &[f64], d_scale: f64) -> StateSpace {
    let mut it = v.iter().copied().cycle();
    let mut a = DMatrix::from_fn(n, n, |_, _| it.next().unwrap());
    let b = DMatrix::from_fn(n, m, |_, _| it.next().unwrap());
    let c = DMatrix::from_fn(p, n, |_, _| it.next().unwrap());
    let d = DMatrix::from_fn(p, m, |_, _| d_scale * it.next().unwrap());
    for i in 0..n {
        a[(i, i)] -= 2.5; // keep poles off the test frequencies
    }
    StateSpace::new(a, b, c, d).unwrap()
}

fn names(prefix: &str, k: usize) -> Vec<String> {
    (0..k).map(|i| format!("{prefix}{i}")).collect()
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(|s| s.as_str()).collect()
}

/// Largest entry-wise mismatch of the two frequency responses, relative to their size.
fn mismatch(x: &StateSpace, y: &StateSpace) -> f64 {
    [0.01, 0.1, 0.7, 2.0, 10.0, 100.0]
        .iter()
        .map(|&w| {
            let s = Complex64::new(0.0, w);
            let (a, b) = (x.eval(s), y.eval(s));
            (&a - &b).norm() / a.norm().max(b.norm()).max(1e-12)
        })
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::MEDIUM))]

    #[test]
    fn series_by_names(
        n1 in 0usize..=3, n2 in 0usize..=3, m in 1usize..=2, k in 1usize..=2, p in 1usize..=2,
        v in proptest::collection::vec(-1.0f64..1.0, 40),
    ) {
        let g1 = random_ss(n1, m, k, &v, 1.0);
        let g2 = random_ss(n2, k, p, &v[7..], 1.0);
        let (u, z, y) = (names("u", m), names("z", k), names("y", p));
        let bd = connect(
            &[
                Block::new(g1.clone(), &refs(&u), &refs(&z)).unwrap(),
                Block::new(g2.clone(), &refs(&z), &refs(&y)).unwrap(),
            ],
            &refs(&u),
            &refs(&y),
        ).unwrap();
        let direct = g1.series(&g2).unwrap();
        prop_assert_eq!(bd.n_states(), n1 + n2);
        prop_assert!(mismatch(&bd, &direct) < 1e-12);
    }

    #[test]
    fn parallel_by_names(
        n1 in 0usize..=3, n2 in 0usize..=3, m in 1usize..=2, p in 1usize..=2,
        v in proptest::collection::vec(-1.0f64..1.0, 40),
    ) {
        let g1 = random_ss(n1, m, p, &v, 1.0);
        let g2 = random_ss(n2, m, p, &v[5..], 1.0);
        let (u, a, b, y) = (names("u", m), names("a", p), names("b", p), names("y", p));
        let mut blocks = vec![
            Block::new(g1.clone(), &refs(&u), &refs(&a)).unwrap(),
            Block::new(g2.clone(), &refs(&u), &refs(&b)).unwrap(),
        ];
        for i in 0..p {
            blocks.push(Block::sum(&[a[i].as_str(), b[i].as_str()], &y[i]).unwrap());
        }
        let bd = connect(&blocks, &refs(&u), &refs(&y)).unwrap();
        let direct = g1.parallel(&g2).unwrap();
        prop_assert!(mismatch(&bd, &direct) < 1e-12);
    }

    #[test]
    fn feedback_by_names(
        n1 in 0usize..=3, n2 in 0usize..=3, m in 1usize..=2, p in 1usize..=2,
        positive in proptest::bool::ANY,
        v in proptest::collection::vec(-1.0f64..1.0, 40),
    ) {
        // D scaled by 0.3 so that I − σ D2 D1 stays regular (an algebraic loop with a
        // unique solution, which connect must solve as feedback does)
        let g1 = random_ss(n1, m, p, &v, 0.3);
        let g2 = random_ss(n2, p, m, &v[3..], 0.3);
        let (sign, sg) = if positive { (FeedbackSign::Positive, "+") } else { (FeedbackSign::Negative, "-") };
        let (r, e, y, f) = (names("r", m), names("e", m), names("y", p), names("f", m));
        let mut blocks = vec![
            Block::new(g1.clone(), &refs(&e), &refs(&y)).unwrap(),
            Block::new(g2.clone(), &refs(&y), &refs(&f)).unwrap(),
        ];
        for i in 0..m {
            let fb = format!("{sg}{}", f[i]);
            blocks.push(Block::sum(&[r[i].as_str(), fb.as_str()], &e[i]).unwrap());
        }
        let bd = connect(&blocks, &refs(&r), &refs(&y)).unwrap();
        let direct = g1.feedback_with_sign(&g2, sign).unwrap();
        prop_assert_eq!(bd.n_states(), n1 + n2);
        let err = mismatch(&bd, &direct);
        prop_assert!(err < 1e-10, "mismatch {}", err);
    }

    #[test]
    fn one_block_is_itself(
        n in 0usize..=4, m in 1usize..=3, p in 1usize..=3,
        v in proptest::collection::vec(-1.0f64..1.0, 40),
    ) {
        let g = random_ss(n, m, p, &v, 1.0);
        let (u, y) = (names("u", m), names("y", p));
        let bd = connect(&[Block::new(g.clone(), &refs(&u), &refs(&y)).unwrap()], &refs(&u), &refs(&y)).unwrap();
        prop_assert_eq!(bd, g);
    }
}

#[test]
fn external_input_as_output_and_outputs_in_any_order() {
    let g = TransferFunction::new(&[2.0], &[1.0, 1.0]).unwrap();
    let bd = connect(
        &[Block::from_tf(&g, "u", "y").unwrap()],
        &["u"],
        &["y", "u", "y"],
    )
    .unwrap();
    assert_eq!(bd.n_outputs(), 3);
    let s = Complex64::new(0.0, 1.0);
    let r = bd.eval(s);
    assert!((r[(0, 0)] - g.eval(s)).norm() < 1e-15);
    assert_eq!(r[(1, 0)], Complex64::new(1.0, 0.0));
    assert_eq!(r[(2, 0)], r[(0, 0)]);
}
