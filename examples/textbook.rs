//! Every number of the chapter, computed by the library's models and compared with the
//! chapter's value.
//!
//! Run with `cargo run --release --example textbook`. Prints one table: equation number,
//! quantity, the chapter's value, the computed value, the relative difference and a mark.
//! A row is a **check** (the computed value must match the chapter's within the precision
//! the chapter prints: half a unit of its last digit, unless the row says "exact") or a
//! **slip** (a place where the chapter and the physics disagree: shown, marked `SLIP`, and
//! not counted). Exits non-zero if any check misses. Where the chapter prints a formula and
//! no number (pendulum, maglev, saturation, Example 4-9-3), the row applies the formula to
//! the model's documented defaults, and the computed value comes from the library's exact
//! linearisation, equilibrium search or RK4.

use dynsys::Result;
use dynsys::format::number;
use dynsys::linearize::{Unknown, equilibrium, linearize};
use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::models::fin_servo::{FinServo, FinServoParams};
use dynsys::models::maglev::Maglev;
use dynsys::models::nonlinear_examples::InverseSquareSystem;
use dynsys::models::pendulum::Pendulum;
use dynsys::models::quarter_car::QuarterCar;
use dynsys::models::saturation::{SaturationParams, SaturationSystem};
use dynsys::models::tanks::{self, PneumaticTank};
use dynsys::sim::{Rk4, Zero};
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
    let p = *fin.params();
    t.check(
        "4-213",
        "fin motor Ki = 9.0 oz-in/A in N-m/A = Kb",
        "0.0636",
        units::oz_in_to_n_m(p.ki),
    );
    t.check("4-305", "J_t = Jm + N^2 JL (oz-in-s^2)", "0.0002", p.jt());
    let as_printed = FinServoParams { jl: 0.001, ..p };
    t.slip(
        "4-305",
        "J_t with the printed 0.001/100",
        "0.0002",
        as_printed.jt(),
        "seed prints 0.0001 + 0.001/100; 0.01/100 is meant",
    );
    t.check("4-305", "B_t = Bm + N^2 BL (oz-in-s)", "0.015", p.bt());
    t.check(
        "4-307",
        "Ra + K1 K2 = 5 + 5 (ohm)",
        "10",
        p.la / fin.tau_a(),
    );
    t.check(
        "4-307",
        "tau_a = La/(Ra + K1 K2) (s)",
        "0.0003",
        fin.tau_a(),
    );
    t.check("4-308", "tau_t = Jt/Bt (s)", "0.01333", fin.tau_t());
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
    let m = DcMotor::new(DcMotorParams::default().with_kb_equal_ki())?;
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
        PneumaticTank::chapter().time_constant(),
        "7.57e-3 cut to 7.5e-3, not rounded",
    );
    t.slip(
        "4-304",
        "tau with R_air = 287.05 (s)",
        "7.5e-3",
        PneumaticTank::default().time_constant(),
        "follows from the R_air slip",
    );
    Ok(())
}

fn quarter_car(t: &mut Table) -> Result<()> {
    let car = QuarterCar::default();
    let pole = car.relative_state_space().damp()?[0];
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

/// The nonlinear models (models-nl): linearised with the library's exact AD Jacobians
/// (`linearize`) and equilibria (`equilibrium`), compared with the chapter's closed forms on
/// the models' documented defaults (the chapter prints no numbers for them).
fn nonlinear(t: &mut Table) -> Result<()> {
    let p = Pendulum::default();
    let (g, l) = (p.params().g, p.params().l);
    let lin = linearize(&p, &[0.0, 0.0], &[0.0])?;
    t.exact(
        "4-257",
        "pendulum a = -g/l at theta = 0",
        -g / l,
        lin.a()[(1, 0)],
    );
    let w = lin.state_space().poles()?[0].im.abs();
    t.exact(
        "4-265",
        "pendulum w = sqrt(g/l) from the poles",
        (g / l).sqrt(),
        w,
    );
    // the period measured on an RK4 run of the nonlinear pendulum at 0.01 rad: two upward
    // zero crossings of theta, interpolated; the true period exceeds 2 pi sqrt(l/g) by
    // theta0^2/16 = 6e-6 relative, so the row allows 2e-5
    let period = 2.0 * std::f64::consts::PI * (l / g).sqrt();
    let run = Rk4::new(1e-4)?.forced_response(&p, &Zero(1), &[0.01, 0.0], 2.5 * period)?;
    let (tt, th) = (run.times(), run.state(0));
    let ups: Vec<f64> = (1..tt.len())
        .filter(|&k| th[k - 1] < 0.0 && th[k] >= 0.0)
        .map(|k| tt[k - 1] + (tt[k] - tt[k - 1]) * (-th[k - 1]) / (th[k] - th[k - 1]))
        .collect();
    let measured = if ups.len() >= 2 {
        ups[1] - ups[0]
    } else {
        f64::NAN
    };
    t.rows.push(Row {
        eq: "4-265",
        what: "pendulum period, RK4 at 0.01 rad (s)".into(),
        book: period,
        got: measured,
        tol: 2e-5 * period,
        kind: Kind::Check,
        note: "2 pi sqrt(l/g)",
    });
    let inv = linearize(&p, &[std::f64::consts::PI, 0.0], &[0.0])?;
    t.exact(
        "4-256",
        "inverted pendulum a = +g/l",
        g / l,
        inv.a()[(1, 0)],
    );
    // (4-264) calls theta'' + w^2 sin(theta) = 0 the linearised equation: at theta = 0.5 rad
    // the linearised model's acceleration is -w^2 theta, not -w^2 sin(theta)
    let theta = 0.5;
    let acc_lin = lin.predict_derivative(&[theta, 0.0], &[0.0])?[1];
    rows_slip_value(
        t,
        "4-264",
        "linearised theta'' at theta = 0.5 rad",
        -(g / l) * f64::sin(theta),
        acc_lin,
        "(4-264) writes sin(theta) where theta is meant",
    );

    let s = SaturationSystem::new(SaturationParams { k: 2.0 })?;
    let at0 = linearize(&s, &[0.0, 0.0], &[])?;
    t.exact(
        "4-S9",
        "saturation a = K at x01 = 0 (K = 2)",
        2.0,
        at0.a()[(1, 0)],
    );
    let deep = linearize(&s, &[10.0, 0.0], &[])?;
    t.exact(
        "4-S8",
        "saturation a = K e^(-K |x01|), x01 = 10",
        2.0 * (-20.0f64).exp(),
        deep.a()[(1, 0)],
    );

    let ball = Maglev::default();
    let mp = *ball.params();
    let x01 = 0.01;
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    let eq = equilibrium(&ball, &[x01, 0.0, 0.05], &[0.5], &free)?;
    t.exact(
        "4-284",
        "maglev i0 = sqrt(M g x01), x01 = 0.01 m (A)",
        (mp.m * mp.g * x01).sqrt(),
        eq.state[2],
    );
    let a = eq.linearization.a();
    t.exact("4-285", "maglev A*[2][1] = g/x01", mp.g / x01, a[(1, 0)]);
    t.exact(
        "4-285",
        "maglev A*[2][3] = -2 sqrt(g/(M x01))",
        -2.0 * (mp.g / (mp.m * x01)).sqrt(),
        a[(1, 2)],
    );
    t.exact("4-285", "maglev A*[3][3] = -R/L", -mp.r / mp.l, a[(2, 2)]);
    t.exact(
        "4-286",
        "maglev B*[3] = 1/L",
        1.0 / mp.l,
        eq.linearization.b()[(2, 0)],
    );

    // Example 4-9-3 on its nominal trajectory x01 = 1 - t, x02 = 1, u0 = 0 (4-275)
    let tt = 0.25;
    let x0 = InverseSquareSystem.nominal_trajectory(tt);
    let lin = linearize(&InverseSquareSystem, &x0, &[0.0])?;
    t.exact("4-275", "Example 4-9-3 A*[1][2] = 2", 2.0, lin.a()[(0, 1)]);
    t.exact(
        "4-275",
        "Example 4-9-3 B*[2] = 1 - t, t = 0.25",
        1.0 - tt,
        lin.b()[(1, 0)],
    );
    Ok(())
}

/// A slip row whose chapter value is computed from the chapter's (mis-printed) formula.
fn rows_slip_value(
    t: &mut Table,
    eq: &'static str,
    what: &str,
    book: f64,
    got: f64,
    why: &'static str,
) {
    t.rows.push(Row {
        eq,
        what: what.into(),
        book,
        got,
        tol: 1e-12 * book.abs(),
        kind: Kind::Slip(why),
        note: "",
    });
}

fn main() -> Result<()> {
    let mut t = Table::default();
    dc_motor(&mut t)?;
    fin_servo(&mut t)?;
    tanks(&mut t)?;
    quarter_car(&mut t)?;
    nonlinear(&mut t)?;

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
            "{:<7} {:<42} {:>13.7} {:>13.7} {:>9.2}  {}",
            r.eq,
            r.what,
            number(r.book),
            number(r.got),
            number(rel),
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
