//! Hostile input to block diagrams and signal-flow graphs (issue 11): Mason's formula on graphs
//! whose loop combinations explode (bounded in time and memory, no recursion on the stack),
//! gains that overflow, names listed twice, and malformed JSON of delayed blocks. Nothing may
//! panic, hang past a second or return `Ok` with a wrong or non-finite value.

use std::time::{Duration, Instant};

use dynsys::prelude::*;
use dynsys::sfg::{MAX_GAIN_WORK, MAX_LOOP_SET_ENTRIES, SignalFlowGraph};

/// A graph r → x0 → x1 → … with a self-loop of gain `g` at every node: `n` disjoint loops.
fn chain_of_self_loops(n: usize, g: &TransferFunction) -> SignalFlowGraph {
    let mut sfg = SignalFlowGraph::new();
    sfg.add_branch("r", "x0", 1.0).unwrap();
    for i in 0..n {
        sfg.add_branch(&format!("x{i}"), &format!("x{i}"), g.clone())
            .unwrap();
        if i + 1 < n {
            sfg.add_branch(&format!("x{i}"), &format!("x{}", i + 1), 1.0)
                .unwrap();
        }
    }
    sfg
}

/// Runs `f` and checks it took less than a second (generous for a debug build).
fn quick<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    assert!(
        t.elapsed() < Duration::from_secs(1),
        "{what} took {:?}",
        t.elapsed()
    );
    out
}

/// The issue's cases: 16 disjoint loops of dynamic branches took 2.6–16 s; 2 000 self-loops
/// used 1.5 GB before `TooComplex`; 10 000 overflowed the stack (recursion in the search of
/// the non-touching sets).
#[test]
fn masons_formula_is_bounded_in_time_and_memory() {
    let lag = TransferFunction::new(&[-1.0], &[1.0, 1.0]).unwrap();
    // 16 disjoint dynamic loops: 2^16 terms of Δ, each a product of 16 polynomials
    let g = chain_of_self_loops(16, &lag);
    match quick("16 disjoint loops", || g.mason("r", "x15")) {
        Err(Error::TooComplex { limit, .. }) => assert_eq!(limit, MAX_GAIN_WORK),
        other => panic!("{other:?}"),
    }
    // fewer loops: the answer, Π 1/(s + 2) along the chain (each node x/(1 − L) = 1/(s+2)·(s+1)…)
    let g = chain_of_self_loops(6, &lag);
    let m = quick("6 disjoint loops", || g.mason("r", "x5")).unwrap();
    // each self-loop L = −1/(s+1) turns its node's gain into 1/(1 − L) = (s + 1)/(s + 2)
    let s = Complex64::new(0.0, 0.7);
    let want = ((s + 1.0) / (s + 2.0)).powi(6);
    assert!((m.gain().eval(s) - want).norm() < 1e-12 * want.norm());
    for n in [2_000, 10_000] {
        let g = chain_of_self_loops(n, &TransferFunction::gain(0.5));
        match quick(&format!("{n} self-loops"), || g.mason("r", "x1")) {
            Err(Error::TooComplex { .. }) => {}
            other => panic!("{n}: {other:?}"),
        }
        match quick(&format!("{n} self-loops, sets"), || {
            g.non_touching_loop_sets()
        }) {
            Err(Error::TooComplex { limit, .. }) => assert_eq!(limit, MAX_LOOP_SET_ENTRIES),
            other => panic!("{n}: {other:?}"),
        }
    }
}

/// Loop gains whose product overflows were silently zeroed as rounding noise.
#[test]
fn overflow_in_loop_gains_is_an_error() {
    let big = TransferFunction::gain(1e200);
    let mut g = SignalFlowGraph::new();
    g.add_branch("r", "a", 1.0).unwrap();
    g.add_branch("a", "a", big.clone()).unwrap();
    g.add_branch("a", "b", 1.0).unwrap();
    g.add_branch("b", "b", big).unwrap();
    match g.mason("r", "b") {
        Err(Error::NonFinite { what, .. }) => assert!(what.contains("overflows"), "{what}"),
        other => panic!("{other:?}"),
    }
}

/// Two external inputs of the same name said "driven by more than one output".
#[test]
fn an_external_input_listed_twice_says_so() {
    let b = Block::gain(2.0, "u", "y").unwrap();
    let e = connect(&[b], &["u", "u"], &["y"]).unwrap_err();
    assert_eq!(e, Error::DuplicateInput { name: "u".into() });
    assert!(
        e.to_string()
            .contains("external input `u` is listed more than once"),
        "{e}"
    );
}
