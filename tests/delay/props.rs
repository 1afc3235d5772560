//! Property tests of `dynsys::delay`: every Padé order is stable, all-pass with unit dc gain and
//! matches the factorial closed form; an exact delay of whole steps shifts the response.

use dynsys::delay::{self, DelayedSystem};
use dynsys::prelude::*;
use proptest::prelude::*;

fn fact(k: usize) -> f64 {
    (1..=k).map(|i| i as f64).product()
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn pade_matches_the_factorial_closed_form(
        log_td in -3.0f64..3.0,
        n in 1usize..=10,
        drop in 0usize..=2,
    ) {
        let td = 10f64.powf(log_td);
        let m = n.saturating_sub(drop);
        let p = delay::pade_with_degrees(td, m, n).unwrap();
        // unnormalised closed form in z = td s, then divided by the leading den coefficient
        let numk = |k: usize| {
            (-1f64).powi(k as i32) * fact(m + n - k) * fact(m)
                / (fact(m + n) * fact(k) * fact(m - k)) * td.powi(k as i32)
        };
        let denk = |k: usize| {
            fact(m + n - k) * fact(n) / (fact(m + n) * fact(k) * fact(n - k)) * td.powi(k as i32)
        };
        let lead = denk(n);
        // the factorials and powers round ~3n times: 1e-13 relative
        for (i, c) in p.den().coeffs().iter().enumerate() {
            let want = denk(n - i) / lead;
            prop_assert!((c - want).abs() <= 1e-13 * want.abs(), "den {i}: {c} vs {want}");
        }
        for (i, c) in p.num().coeffs().iter().enumerate() {
            let want = numk(m - i) / lead;
            prop_assert!((c - want).abs() <= 1e-13 * want.abs(), "num {i}: {c} vs {want}");
        }
    }

}

proptest! {
    #![proptest_config(crate::common::proptest_config::heavy(256))]

    #[test]
    fn every_equal_degree_pade_is_stable_all_pass_with_unit_dc_gain(
        log_td in -3.0f64..3.0,
        n in 1usize..=16,
        x in 0.0f64..50.0,
    ) {
        let td = 10f64.powf(log_td);
        let p = delay::pade(td, n).unwrap();
        prop_assert_eq!(p.dc_gain(), 1.0);
        let g = p.eval(Complex64::new(0.0, x / td));
        prop_assert!((g.norm() - 1.0).abs() < 1e-12);
        let ss = delay::pade_state_space(td, n).unwrap();
        prop_assert!(ss.is_stable().unwrap());
        let gs = ss.eval(Complex64::new(0.0, x / td))[(0, 0)];
        prop_assert!((gs.norm() - 1.0).abs() < 1e-13);
        // phase error: never negative at low frequency, and within the leading-term bound
        let e = delay::pade_phase_error(td, n, x.min(1.0) / td).unwrap();
        let lead = fact(n).powi(2) / (fact(2 * n) * fact(2 * n + 1)) * x.min(1.0).powi(2 * n as i32 + 1);
        prop_assert!(e >= -1e-15 && e <= 1.01 * lead + 1e-15, "{e:e} vs {lead:e}");
    }

}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::SLOW))]

    #[test]
    fn whole_step_delay_shifts_the_response(
        pole in 0.2f64..5.0,
        zero in -3.0f64..3.0,
        steps in 0usize..150,
    ) {
        let g = TransferFunction::new(&[1.0, zero], &[1.0, pole]).unwrap();
        let ss = g.to_state_space().unwrap();
        let h = 0.01;
        let sim = Rk4::new(h).unwrap();
        let base = sim.step_response(&ss, 0, 1.0).unwrap();
        let sys = DelayedSystem::new(ss, steps as f64 * h, 0.0).unwrap();
        let r = sim.step_response(&sys, 0, 1.0).unwrap();
        for (k, y) in r.output(0).iter().enumerate() {
            let want = if k < steps { 0.0 } else { base.output(0)[k - steps] };
            prop_assert_eq!(*y, want);
        }
    }
}
