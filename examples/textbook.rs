//! Every number of the chapter, computed by the library's models and compared with the
//! chapter's value.
//!
//! Run with `cargo run --release --example textbook`. Prints one table: equation number,
//! quantity, the chapter's value, the computed value, the relative difference and a mark.
//! A row is a **check** (the computed value must match the chapter's within the precision
//! the chapter prints: half a unit of its last digit, unless the row says "exact") or a
//! **slip** (a place where the chapter and the physics disagree: shown, marked `SLIP`, and
//! not counted). Exits non-zero if any check misses.

use dynsys::Result;
use dynsys::models::dc_motor::DcMotor;
use dynsys::models::fin_servo::FinServo;
use dynsys::models::quarter_car::QuarterCar;
use dynsys::models::tanks::{self, PneumaticTank};
use dynsys::units;

enum Kind {
    Check,
    Slip(&'static str),
}

struct Row {
    eq: &'static str,
    what: String,
    book: f64,
    got: f64,
    /// absolute tolerance implied by the digits the chapter prints
    tol: f64,
    kind: Kind,
    note: &'static str,
}

/// Value and half a unit of the last digit of a number as printed, e.g. "0.01333" gives
/// (0.01333, 0.000005) and "7.5e-3" gives (0.0075, 0.00005).
fn printed(s: &str) -> (f64, f64) {
    let (mantissa, exp) = match s.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().expect("exponent")),
        None => (s, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let v: f64 = s.parse().expect("a number");
    (v, 0.5 * 10f64.powi(exp - decimals))
}

#[derive(Default)]
struct Table {
    rows: Vec<Row>,
}

impl Table {
    /// A check against a number as the chapter prints it, times `scale` (for rows like
    /// "4500 K").
    fn check(&mut self, eq: &'static str, what: impl Into<String>, book: &str, got: f64) {
        self.check_scaled(eq, what, book, 1.0, got, "");
    }

    fn check_scaled(
        &mut self,
        eq: &'static str,
        what: impl Into<String>,
        book: &str,
        scale: f64,
        got: f64,
        note: &'static str,
    ) {
        let (v, h) = printed(book);
        self.rows.push(Row {
            eq,
            what: what.into(),
            book: v * scale,
            got,
            tol: h * scale.abs(),
            kind: Kind::Check,
            note,
        });
    }

    /// A check of an identity the chapter states (no rounding involved).
    fn exact(&mut self, eq: &'static str, what: impl Into<String>, book: f64, got: f64) {
        self.rows.push(Row {
            eq,
            what: what.into(),
            book,
            got,
            tol: 1e-12 * book.abs().max(1.0),
            kind: Kind::Check,
            note: "exact",
        });
    }

    /// A documented disagreement between the chapter and the physics.
    fn slip(
        &mut self,
        eq: &'static str,
        what: impl Into<String>,
        book: &str,
        got: f64,
        why: &'static str,
    ) {
        let (v, h) = printed(book);
        self.rows.push(Row {
            eq,
            what: what.into(),
            book: v,
            got,
            tol: h,
            kind: Kind::Slip(why),
            note: "",
        });
    }
}

fn fin_servo(t: &mut Table) -> Result<()> {
    let fin = FinServo::default();
    t.check(
        "4-213",
        "fin motor Ki = 9.0 oz-in/A in N-m/A = Kb",
        "0.0636",
        units::oz_in_to_n_m(fin.ki),
    );
    t.check("4-305", "J_t = Jm + N^2 JL (oz-in-s^2)", "0.0002", fin.jt());
    let as_printed = FinServo { jl: 0.001, ..fin };
    t.slip(
        "4-305",
        "J_t with the printed 0.001/100",
        "0.0002",
        as_printed.jt(),
        "seed prints 0.0001 + 0.001/100; 0.01/100 is meant",
    );
    t.check("4-305", "B_t = Bm + N^2 BL (oz-in-s)", "0.015", fin.bt());
    t.check(
        "4-307",
        "Ra + K1 K2 = 5 + 5 (ohm)",
        "10",
        fin.la / fin.tau_a()?,
    );
    t.check(
        "4-307",
        "tau_a = La/(Ra + K1 K2) (s)",
        "0.0003",
        fin.tau_a()?,
    );
    t.check("4-308", "tau_t = Jt/Bt (s)", "0.01333", fin.tau_t()?);
    for k in [1.0, 10.0, 100.0] {
        let g = fin.reduced_forward_path(k)?.normalized();
        t.check_scaled(
            "4-S-2",
            format!("G numerator 4500 K, K = {k}"),
            "4500",
            k,
            g.num().coeff(0),
            "",
        );
        t.check(
            "4-S-2",
            format!("G pole 361.2, K = {k}"),
            "361.2",
            g.den().coeff(1),
        );
        let (wn, zeta) = fin.reduced_wn_zeta(k)?;
        // sqrt(4500 K): half the relative precision of the printed 4500
        let (v, h) = printed("4500");
        let book = (v * k).sqrt();
        t.rows.push(Row {
            eq: "4-S-3",
            what: format!("w_n = sqrt(4500 K) (rad/s), K = {k}"),
            book,
            got: wn,
            tol: 0.5 * h / v * book,
            kind: Kind::Check,
            note: "",
        });
        t.check_scaled(
            "4-S-4",
            format!("zeta = 2.692/sqrt(K), K = {k}"),
            "2.692",
            1.0 / k.sqrt(),
            zeta,
            "",
        );
        let cl = fin
            .reduced_closed_loop(k)?
            .transfer_function(0, 0)?
            .normalized();
        t.check(
            "4-S-5",
            format!("s^1 coefficient 361.2, K = {k}"),
            "361.2",
            cl.den().coeff(1),
        );
        t.check_scaled(
            "4-S-5",
            format!("s^0 coefficient 4500 K, K = {k}"),
            "4500",
            k,
            cl.den().coeff(0),
            "",
        );
    }
    Ok(())
}

fn dc_motor(t: &mut Table) -> Result<()> {
    let m = DcMotor::default().with_kb_equal_ki();
    let (ia, wm) = (1.5, 120.0);
    t.exact(
        "4-213",
        "Ki = Kb (SI): eb ia / (Tm wm)",
        1.0,
        m.electrical_power(ia, wm) / m.mechanical_power(ia, wm),
    );
    t.exact("4-214", "746 W in hp", 1.0, units::watts_to_hp(746.0));
    t.exact(
        "4-215",
        "550 ft-lb/s in hp",
        1.0,
        units::ft_lb_per_s_to_hp(550.0),
    );
    t.check(
        "4-217",
        "Kb/Ki = 746/550 (Ki in ft-lb/A)",
        "1.356",
        units::KB_PER_KI_FT_LB_CHAPTER,
    );
    t.check_scaled(
        "4-217",
        "Kb/Ki from the exact ft-lb",
        "1.356",
        1.0,
        units::kb_from_ki_ft_lb(1.0)?,
        "1 ft-lb = 1.35582 N-m",
    );
    Ok(())
}

fn tanks(t: &mut Table) -> Result<()> {
    t.check_scaled(
        "4-304",
        "R_air, the chapter's conversion",
        "88.63",
        1.0,
        tanks::chapter_gas_constant_conversion(),
        "its arithmetic, reproduced",
    );
    t.slip(
        "4-304",
        "R_air = 53.35 ft-lbf/(lbm R) in SI",
        "88.63",
        units::gas_constant_english_to_si(units::R_AIR_ENGLISH),
        "divides by 9/5 where it should multiply",
    );
    t.slip(
        "4-304",
        "tau with the chapter's R_air (s)",
        "7.5e-3",
        PneumaticTank::chapter().time_constant()?,
        "7.57e-3 cut to 7.5e-3, not rounded",
    );
    t.slip(
        "4-304",
        "tau with R_air = 287.05 (s)",
        "7.5e-3",
        PneumaticTank::default().time_constant()?,
        "follows from the R_air slip",
    );
    Ok(())
}

fn quarter_car(t: &mut Table) -> Result<()> {
    let car = QuarterCar::default();
    let pole = car.relative_state_space()?.damp()?[0];
    t.check_scaled(
        "4-323",
        "w_n^2 = k/m from the poles (1/s^2)",
        "2.7135",
        0.1,
        pole.wn * pole.wn,
        "k = 2.7135, m = 10",
    );
    t.check_scaled(
        "4-323",
        "2 zeta w_n = c/m from the poles (1/s)",
        "0.9135",
        0.1,
        2.0 * pole.zeta * pole.wn,
        "c = 0.9135, m = 10",
    );
    Ok(())
}

fn main() -> Result<()> {
    let mut t = Table::default();
    dc_motor(&mut t)?;
    fin_servo(&mut t)?;
    tanks(&mut t)?;
    quarter_car(&mut t)?;

    println!(
        "{:<7} {:<42} {:>13} {:>13} {:>9}  mark",
        "eq.", "quantity", "chapter", "computed", "rel.diff"
    );
    let (mut checks, mut misses, mut slips) = (0, 0, 0);
    for r in &t.rows {
        let rel = (r.got - r.book).abs() / r.book.abs().max(f64::MIN_POSITIVE);
        let ok = (r.got - r.book).abs() <= r.tol;
        let mark = match r.kind {
            Kind::Check => {
                checks += 1;
                if ok {
                    format!("ok {}", r.note)
                } else {
                    misses += 1;
                    format!("MISS {}", r.note)
                }
            }
            Kind::Slip(why) => {
                slips += 1;
                format!("SLIP: {why}")
            }
        };
        println!(
            "{:<7} {:<42} {:>13.6e} {:>13.6e} {:>9.2e}  {}",
            r.eq,
            r.what,
            r.book,
            r.got,
            rel,
            mark.trim_end()
        );
    }
    println!(
        "\n{} rows: {checks} checks, {misses} misses; {slips} slips of the chapter marked",
        t.rows.len()
    );
    if misses > 0 {
        std::process::exit(1);
    }
    Ok(())
}
