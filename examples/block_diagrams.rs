//! Block diagrams and signal-flow graphs of the chapter: what Mason's gain formula finds for
//! the dc motor's state diagram (Fig. 4-71) and the fin servo (Fig. 4-79), and the closed
//! loops built from named signals.
//!
//! Run with `cargo run --example block_diagrams`. Prints only.
//!
//! The models are the library's (`dynsys::models`). The dc motor's parameters are not in the
//! chapter; the ones here are a small servo motor: Ra = 1.2 Ω, La = 0.002 H, Ki = Kb = 0.05
//! (SI), Jm = 5e-5 kg-m², Bm = 1e-4 N-m-s. The fin servo uses the chapter's values (Example
//! 4-11-1, `FinServo::default()`) with K = 1.

use dynsys::Result;
use dynsys::format::{complex, matrix, number};
use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::models::fin_servo::{FinServo, FinServoParams};
use dynsys::prelude::*;
use dynsys::sfg::one_line;

fn main() -> Result<()> {
    // ---------------------------------------------------------------- dc motor, Fig. 4-71
    let params = DcMotorParams {
        ra: 1.2,
        la: 0.002,
        ki: 0.05,
        kb: 0.05,
        jm: 5e-5,
        bm: 1e-4,
    };
    let dc_motor = DcMotor::new(params)?;
    let DcMotorParams {
        ra,
        la,
        ki,
        kb,
        jm,
        bm,
    } = params;
    let int = TransferFunction::integrator();
    let mut motor = SignalFlowGraph::new();
    motor.add_branch("Ea", "s·ia", 1.0 / la)?;
    motor.add_branch("s·ia", "ia", int.clone())?;
    motor.add_branch("ia", "s·ia", -ra / la)?;
    motor.add_branch("ia", "s·ωm", ki / jm)?;
    motor.add_branch("s·ωm", "ωm", int.clone())?;
    motor.add_branch("ωm", "s·ωm", -bm / jm)?;
    motor.add_branch("ωm", "s·ia", -kb / la)?;
    motor.add_branch("ωm", "θm", int.clone())?;
    motor.add_branch("TL", "s·ωm", -1.0 / jm)?;

    println!("== dc motor, state diagram (Fig. 4-71)\n");
    let m = motor.mason("Ea", "θm")?;
    println!("{m}\n");
    let want = TransferFunction::new(&[ki], &[la * jm, ra * jm + bm * la, kb * ki + ra * bm, 0.0])?;
    println!("(4-209) from the chapter's formula:  {}", one_line(&want));
    println!(
        "worst relative mismatch Mason vs (4-209), 1e-2..1e5 rad/s: {:.1e}\n",
        worst(|s| m.gain().eval(s), |s| want.eval(s))
    );
    let ss = motor.to_state_space(&["Ea", "TL"], &["ia", "ωm", "θm"])?;
    println!(
        "state diagram → state space, states {:?} (4-208):\nA =\n{}\nB =\n{}",
        motor.state_nodes(),
        matrix(ss.a()),
        matrix(ss.b())
    );
    let model = dc_motor.state_space();
    println!(
        "largest difference from the model's own (4-208): A {:.1e}, B {:.1e}",
        (ss.a() - model.a()).abs().max(),
        (ss.b() - model.b()).abs().max()
    );

    // ----------------------------------------------------------- fin servo, Fig. 4-79
    let fin = FinServo::default();
    let k = 1.0;
    let FinServoParams {
        ks,
        k1,
        k2,
        kt,
        ra,
        la,
        ki,
        kb,
        n,
        ..
    } = *fin.params();
    let (jt, bt) = (fin.params().jt(), fin.params().bt()); // (4-305)
    let s = TransferFunction::s();
    let blocks = |closed: bool| -> Result<Vec<Block>> {
        let mut b = vec![
            Block::gain(ks, "θe", "e1")?,
            Block::sum(&["e1", "-et"], "e2")?,
            Block::gain(k, "e2", "e3")?,
            Block::sum(&["e3", "-ec"], "e4")?,
            Block::gain(k1, "e4", "ea")?,
            Block::sum(&["ea", "-eb"], "v")?,
            Block::from_tf(&(1.0 / (la * &s + ra)), "v", "ia")?,
            Block::gain(ki, "ia", "tm")?,
            Block::from_tf(&(1.0 / (jt * &s + bt)), "tm", "ωm")?,
            Block::from_tf(&TransferFunction::integrator(), "ωm", "θm")?,
            Block::gain(n, "θm", "θy")?,
            Block::gain(kt, "ωm", "et")?,
            Block::gain(k2, "ia", "ec")?,
            Block::gain(kb, "ωm", "eb")?,
        ];
        if closed {
            b.push(Block::sum(&["θr", "-θy"], "θe")?);
        }
        Ok(b)
    };

    println!(
        "\n== fin servo, unity feedback (Fig. 4-79), K = {k}: the block diagram read as a signal-flow graph\n"
    );
    let fin = BlockDiagram::from_blocks(blocks(true)?).to_signal_flow_graph()?;
    let m = fin.mason("θr", "θy")?;
    println!("{m}\n");

    let g = connect(&blocks(false)?, &["θe"], &["θy"])?.transfer_function(0, 0)?;
    println!(
        "forward path G(s) = Θy/Θe by connect (4-306): {}\n",
        one_line(&g)
    );
    let cl = connect(&blocks(true)?, &["θr"], &["θy"])?;
    let t = cl.transfer_function(0, 0)?;
    println!(
        "closed loop Θy/Θr by connect: {}\n",
        one_line(&t.normalized())
    );
    let direct = |z: Complex64| {
        let g = ks * k1 * ki * k * n
            / (z * (la * jt * z * z
                + (ra * jt + la * bt + k1 * k2 * jt) * z
                + ra * bt
                + k1 * k2 * bt
                + ki * kb
                + k * k1 * kt * ki));
        g / (1.0 + g)
    };
    println!(
        "worst relative mismatch, closed loop: Mason vs (4-306) {:.1e}, connect vs (4-306) {:.1e}",
        worst(|z| m.gain().eval(z), direct),
        worst(|z| cl.eval(z)[(0, 0)], direct)
    );
    let info = damp(&cl.poles()?);
    for p in info {
        println!(
            "  closed-loop pole {:.7}: ω_n = {:.7} rad/s, ζ = {:.4}",
            complex(p.pole),
            number(p.wn),
            number(p.zeta)
        );
    }

    // La neglected: G = 4500 K / (s (s + 361.2)) (4-S-2), s² + 361.2 s + 4500 K (4-S-5)
    let g0 = TransferFunction::new(
        &[ks * k1 * ki * k * n],
        &[(ra + k1 * k2) * jt, (ra + k1 * k2) * bt + ki * kb, 0.0],
    )?;
    println!(
        "\nLa neglected: G(s) = {} (4-S-2); closed loop {} (4-S-5)",
        one_line(&g0.normalized()),
        one_line(&g0.feedback(&TransferFunction::gain(1.0))?.normalized())
    );
    Ok(())
}

/// Worst relative difference of two responses over 1e-2 … 1e5 rad/s.
fn worst(a: impl Fn(Complex64) -> Complex64, b: impl Fn(Complex64) -> Complex64) -> f64 {
    (0..=70)
        .map(|i| {
            let s = Complex64::new(0.0, 10f64.powf(-2.0 + 0.1 * i as f64));
            let (x, y) = (a(s), b(s));
            (x - y).norm() / x.norm().max(y.norm())
        })
        .fold(0.0, f64::max)
}
