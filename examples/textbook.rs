//! Every number of the chapter, computed by the library and compared with the chapter's value.
//!
//! Run with `cargo run --release --example textbook`. Exits non-zero if any computed value
//! misses the chapter's beyond the precision the chapter prints.

use dynsys::Result;
use dynsys::analysis::second_order;
use dynsys::prelude::*;

struct Row {
    eq: &'static str,
    what: String,
    book: f64,
    got: f64,
    /// relative tolerance implied by the digits the chapter prints
    tol: f64,
    note: &'static str,
}

fn main() -> Result<()> {
    let mut rows = Vec::new();

    // Fin position servo (Example 4-11-1), parameters in the chapter's mixed units.
    let (ks, k1, k2, kt) = (1.0, 10.0, 0.5, 0.0);
    let (ra, la, ki, kb) = (5.0, 0.003, 9.0, 0.0636);
    let (jm, jl, bm, bl, n) = (0.0001, 0.01, 0.005, 1.0, 0.1);
    let jt = jm + n * n * jl;
    let bt = bm + n * n * bl;
    rows.push(Row {
        eq: "4-305",
        what: "J_t".into(),
        book: 0.0002,
        got: jt,
        tol: 1e-12,
        note: "seed prints 0.001/100 for 0.01/100",
    });
    rows.push(Row {
        eq: "4-305",
        what: "B_t".into(),
        book: 0.015,
        got: bt,
        tol: 1e-12,
        note: "",
    });
    let arm = TransferFunction::new(&[1.0], &[la, ra + k1 * k2])?;
    let mech = TransferFunction::new(&[1.0], &[jt, bt])?;
    rows.push(Row {
        eq: "4-307",
        what: "tau_a (s)".into(),
        book: 0.0003,
        got: arm.time_constants()?[0],
        tol: 1e-12,
        note: "",
    });
    rows.push(Row {
        eq: "4-308",
        what: "tau_t (s)".into(),
        book: 0.01333,
        got: mech.time_constants()?[0],
        tol: 5e-4,
        note: "",
    });
    for k in [1.0, 10.0, 100.0] {
        // forward path (4-306), reduced with La = 0 (4-S-2)
        let g = TransferFunction::new(
            &[ks * k1 * ki * k * n],
            &[
                (ra + k1 * k2) * jt,
                (ra + k1 * k2) * bt + ki * kb + k * k1 * kt * ki,
                0.0,
            ],
        )?
        .normalized();
        rows.push(Row {
            eq: "4-S-2",
            what: format!("G numerator 4500 K, K = {k}"),
            book: 4500.0 * k,
            got: g.num().coeff(0),
            tol: 1e-12,
            note: "",
        });
        rows.push(Row {
            eq: "4-S-2",
            what: format!("G pole 361.2, K = {k}"),
            book: 361.2,
            got: g.den().coeff(1),
            tol: 1e-4,
            note: "",
        });
        let cl = g.feedback(&TransferFunction::gain(1.0))?.normalized();
        let (wn, zeta) = second_order(cl.den())?;
        rows.push(Row {
            eq: "4-S-3",
            what: format!("w_n = sqrt(4500 K), K = {k}"),
            book: (4500.0 * k).sqrt(),
            got: wn,
            tol: 1e-12,
            note: "",
        });
        rows.push(Row {
            eq: "4-S-4",
            what: format!("zeta = 2.692/sqrt(K), K = {k}"),
            book: 2.692 / k.sqrt(),
            got: zeta,
            tol: 5e-4,
            note: "",
        });
    }

    println!(
        "{:<7} {:<34} {:>14} {:>14} {:>10}  note",
        "eq.", "quantity", "chapter", "computed", "rel.diff"
    );
    let mut misses = 0;
    for r in &rows {
        let rel = (r.got - r.book).abs() / r.book.abs().max(f64::MIN_POSITIVE);
        let ok = rel <= r.tol;
        if !ok {
            misses += 1;
        }
        println!(
            "{:<7} {:<34} {:>14.6e} {:>14.6e} {:>10.2e}  {}{}",
            r.eq,
            r.what,
            r.book,
            r.got,
            rel,
            if ok { "" } else { "MISS " },
            r.note
        );
    }
    println!("\n{} values, {} misses", rows.len(), misses);
    if misses > 0 {
        std::process::exit(1);
    }
    Ok(())
}
