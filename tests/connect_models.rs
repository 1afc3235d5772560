//! Cross-check against the component models (`dynsys::models`, written independently from
//! the chapter's equations by another developer): the sun tracker's block diagram (Fig. 4-83)
//! linearised at α = 0, built here with `connect` and read as a signal-flow graph for Mason,
//! from the model's own parameters, gives the model's closed-form linearisation and forward
//! path. Frequency responses compared to 1e-10 relative.

use dynsys::models::sun_tracker::SunTracker;
use dynsys::prelude::*;

fn worst(a: &dyn Fn(Complex64) -> Complex64, b: &dyn Fn(Complex64) -> Complex64) -> f64 {
    (0..=70)
        .map(|k| {
            let s = Complex64::new(0.0, 10f64.powf(-2.0 + 0.1 * k as f64));
            let (x, y) = (a(s), b(s));
            (x - y).norm() / x.norm().max(y.norm())
        })
        .fold(0.0, f64::max)
}

const TOL: f64 = 1e-10;

fn blocks(model: &SunTracker, closed: bool) -> Vec<Block> {
    let p = model.params();
    let s = TransferFunction::s();
    let mut v = vec![
        // i_a − i_b ≈ (4 L I / W) α (4-312, 4-313), e_o = −R_F (i_a − i_b) (4-314)
        Block::gain(model.discriminator_gain(), "alpha", "i_diff").unwrap(),
        Block::gain(-p.r_f, "i_diff", "eo").unwrap(),
        // e_a = −K (e_o + e_t) (4-315), e_t = K_t ω_m (4-316)
        Block::sum(&["eo", "et"], "es").unwrap(),
        Block::gain(-p.k, "es", "ea").unwrap(),
        // e_a = R_a i_a + K_b ω_m (4-318, 4-319), T_m = K_i i_a (4-320), J ω' + B ω = T_m
        Block::sum(&["ea", "-eb"], "v").unwrap(),
        Block::gain(1.0 / p.r_a, "v", "ia").unwrap(),
        Block::gain(p.k_i, "ia", "tm").unwrap(),
        Block::from_tf(&(1.0 / (p.j * &s + p.b)), "tm", "wm").unwrap(),
        Block::from_tf(&TransferFunction::integrator(), "wm", "theta_m").unwrap(),
        Block::gain(1.0 / p.n, "theta_m", "theta_o").unwrap(), // (4-317)
        Block::gain(p.k_t, "wm", "et").unwrap(),
        Block::gain(p.k_b, "wm", "eb").unwrap(),
    ];
    if closed {
        v.push(Block::sum(&["theta_r", "-theta_o"], "alpha").unwrap()); // (4-309)
    }
    v
}

#[test]
fn sun_tracker_block_diagram_is_the_models_linearisation() {
    let model = SunTracker::default();
    let lin = model.linearized().unwrap();
    let cl = connect(&blocks(&model, true), &["theta_r"], &["theta_o", "alpha"]).unwrap();
    // the model's closed form G = forward_path(), closed by unity feedback (4-309)
    let g = model.forward_path().unwrap();
    let t = |s: Complex64| g.eval(s) / (1.0 + g.eval(s));
    assert!(worst(&|s| cl.eval(s)[(0, 0)], &t) < TOL);
    assert!(worst(&|s| cl.eval(s)[(1, 0)], &|s| 1.0 / (1.0 + g.eval(s))) < TOL);
    // the model's state-space linearisation: same poles, same responses; compared to 1e-8
    // because its realisation (states θo, ωm with entries 1/n = 0.01 and g = 4e5) is badly
    // scaled and `StateSpace::eval`'s LU solve loses about 1e-9 there (measured 7e-10
    // against its own forward path, while the connect result matches it to 4e-16)
    for out in 0..2 {
        let e = worst(&|s| cl.eval(s)[(out, 0)], &|s| lin.eval(s)[(out, 0)]);
        assert!(e < 1e-8, "output {out}: {e}");
    }
    let open = connect(&blocks(&model, false), &["alpha"], &["theta_o"]).unwrap();
    assert!(worst(&|s| open.eval(s)[(0, 0)], &|s| g.eval(s)) < TOL);
    let sfg = BlockDiagram::from_blocks(blocks(&model, true))
        .to_signal_flow_graph()
        .unwrap();
    let mason = sfg.gain("theta_r", "theta_o").unwrap();
    assert!(worst(&|s| mason.eval(s), &t) < TOL);
}
