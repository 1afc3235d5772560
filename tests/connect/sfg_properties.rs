//! Properties of Mason's gain formula, checked against independent computations:
//! * on the state diagram of a random `StateSpace`, Mason's gain equals `C (sI − A)⁻¹ B + D`
//!   (the LTI core's `eval`), and the diagram turns back into the same model;
//! * on a random graph, Mason's gain equals the solution of the node equations
//!   `x_j = Σ_i g_ij(s) x_i` (a complex linear solve at a test point).

use dynsys::prelude::*;
use dynsys::sfg::SignalFlowGraph;
use proptest::prelude::*;

/// A random model whose poles are moved to Re ≤ −0.5 (ControlSystems' `ssrand` recipe), so
/// that no pole sits near the imaginary-axis test points.
fn random_ss(n: usize, m: usize, p: usize, v: &[f64]) -> StateSpace {
    let mut it = v.iter().copied().cycle();
    let mut a = DMatrix::from_fn(n, n, |_, _| it.next().unwrap());
    let b = DMatrix::from_fn(n, m, |_, _| it.next().unwrap());
    let c = DMatrix::from_fn(p, n, |_, _| it.next().unwrap());
    let d = DMatrix::from_fn(p, m, |_, _| it.next().unwrap());
    let ss0 = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone()).unwrap();
    let shift = ss0
        .poles()
        .unwrap()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.5;
    for i in 0..n {
        a[(i, i)] -= shift.max(0.0);
    }
    StateSpace::new(a, b, c, d).unwrap()
}

fn points() -> Vec<Complex64> {
    [0.05, 0.3, 1.0, 3.0, 20.0]
        .iter()
        .map(|&w| Complex64::new(0.0, w))
        .chain([Complex64::new(1.5, 0.5)])
        .collect()
}

proptest! {
    #![proptest_config(crate::common::proptest_config::heavy(256))]

    #[test]
    fn mason_on_a_state_diagram_is_the_transfer_function(
        n in 1usize..=5,
        m in 1usize..=2,
        p in 1usize..=2,
        v in proptest::collection::vec(-2.0f64..2.0, 60),
    ) {
        let ss = random_ss(n, m, p, &v);
        let g = SignalFlowGraph::from_state_space(&ss);
        for i in 0..p {
            for j in 0..m {
                let mg = g.gain(&format!("u{}", j + 1), &format!("y{}", i + 1)).unwrap();
                // the state diagram has n integrators: the gain has degree n at most
                prop_assert!(mg.den().degree() <= n);
                for s in points() {
                    let want = ss.eval(s)[(i, j)];
                    let got = mg.eval(s);
                    let scale = want.norm().max(ss.d().norm()).max(1e-3);
                    prop_assert!((got - want).norm() <= 1e-9 * scale,
                        "G{i}{j}({s}) = {got} by Mason, {want} direct");
                }
            }
        }
    }

}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::MEDIUM))]

    #[test]
    fn state_diagram_round_trip(
        n in 1usize..=5,
        m in 1usize..=2,
        p in 1usize..=2,
        v in proptest::collection::vec(-2.0f64..2.0, 60),
    ) {
        let ss = random_ss(n, m, p, &v);
        let g = SignalFlowGraph::from_state_space(&ss);
        let ins: Vec<String> = (1..=m).map(|j| format!("u{j}")).collect();
        let outs: Vec<String> = (1..=p).map(|i| format!("y{i}")).collect();
        let ins: Vec<&str> = ins.iter().map(|s| s.as_str()).collect();
        let outs: Vec<&str> = outs.iter().map(|s| s.as_str()).collect();
        let back = g.to_state_space(&ins, &outs).unwrap();
        prop_assert_eq!(back.n_states(), n);
        for s in points() {
            let (x, y) = (ss.eval(s), back.eval(s));
            prop_assert!((&x - &y).norm() <= 1e-12 * x.norm().max(1.0));
        }
    }

    #[test]
    fn mason_solves_the_node_equations(
        nodes in 3usize..=7,
        edges in proptest::collection::vec(
            (0usize..7, 0usize..7, -1.5f64..1.5, 0.0f64..3.0, proptest::bool::ANY), 4..18),
        sr in -0.5f64..0.5,
        si in 0.1f64..3.0,
    ) {
        // node 0 is the source: no branch enters it; branch gains are k or k/(s + a)
        let mut g = SignalFlowGraph::new();
        for i in 0..nodes {
            g.add_node(&format!("n{i}")).unwrap();
        }
        let mut list = Vec::new();
        for &(f, t, k, a, dynamic) in &edges {
            let (f, t) = (f % nodes, t % nodes);
            if t == 0 {
                continue;
            }
            let gain = if dynamic {
                TransferFunction::new(&[k], &[1.0, a]).unwrap()
            } else {
                TransferFunction::gain(k)
            };
            g.add_branch(&format!("n{f}"), &format!("n{t}"), gain.clone()).unwrap();
            list.push((f, t, gain));
        }
        let s = Complex64::new(sr, si);
        // x = G^T x + e0 with x0 = 1: (I − G^T) x = e0
        let mut mat = DMatrix::<Complex64>::identity(nodes, nodes);
        for (f, t, gain) in &list {
            mat[(*t, *f)] -= gain.eval(s);
        }
        let mut rhs = DVector::<Complex64>::zeros(nodes);
        rhs[0] = Complex64::new(1.0, 0.0);
        let lu = mat.clone().lu();
        let x = lu.solve(&rhs);
        prop_assume!(x.is_some());
        let x = x.unwrap();
        // skip nearly singular node equations (Δ(s) ≈ 0): both methods are ill-conditioned
        let inv = mat.clone().try_inverse();
        prop_assume!(inv.is_some());
        let cond = mat.norm() * inv.unwrap().norm();
        prop_assume!(cond < 1e6);
        for k in 1..nodes {
            let got = g.gain("n0", &format!("n{k}")).unwrap().eval(s);
            let scale = x.norm().max(1e-6);
            prop_assert!((got - x[k]).norm() <= 1e-9 * (cond / 100.0).max(1.0) * scale,
                "node {k}: Mason {got}, node equations {}", x[k]);
        }
    }
}
