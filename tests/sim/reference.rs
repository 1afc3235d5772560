//! RK4 against reference data from scipy and python-control (tests/data/sim_reference.json,
//! made by tests/data/gen_sim.py): exact step and sine responses of random stable systems (and
//! two hand-picked ones) from the matrix exponential, and python-control's `step_info`.
use dynsys::prelude::*;
use dynsys::sim::{OnInput, Sine};
use nalgebra::DMatrix;
use serde_json::Value;

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    let (r, c) = (rows.len(), rows.first().map_or(0, |x| x.len()));
    DMatrix::from_fn(r, c, |i, j| rows[i][j])
}

fn data() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/sim_reference.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// StepInput and sine responses at h = 1e-3 agree with the exact answers. Tolerance: the RK4
/// global error bound for these systems is about t_end · (h ρ(A))⁴ ρ(A) / 120 · |x| ≈ 2e-10
/// (t_end = 20, spectral radii below ~4); we allow 1e-9 relative to the signal's size.
#[test]
fn step_and_sine_responses_match_the_matrix_exponential() {
    let d = data();
    let h = d["h"].as_f64().unwrap();
    let t_end = d["t_end"].as_f64().unwrap();
    let w = d["omega"].as_f64().unwrap();
    let times: Vec<f64> = serde_json::from_value(d["t"].clone()).unwrap();
    let sim = Rk4::new(h).unwrap();
    let mut worst: f64 = 0.0;
    for (s, sys) in d["systems"].as_array().unwrap().iter().enumerate() {
        let ss = StateSpace::new(
            matrix(&sys["a"]),
            matrix(&sys["b"]),
            matrix(&sys["c"]),
            matrix(&sys["d"]),
        )
        .unwrap();
        let m = ss.n_inputs();
        let step = sim.step_response(&ss, 0, t_end).unwrap();
        let sine = OnInput {
            signal: Sine {
                amplitude: 1.0,
                omega: w,
                phase: 0.0,
            },
            index: 0,
            n: m,
        };
        let forced = sim
            .forced_response(&ss, &sine, &vec![0.0; ss.n_states()], t_end)
            .unwrap();
        for (r, key) in [(&step, "y_step"), (&forced, "y_sine")] {
            let want = matrix(&sys[key]); // rows: times, columns: outputs
            let scale = want.abs().max().max(1.0);
            for (j, &t) in times.iter().enumerate() {
                let k = (t / h).round() as usize;
                assert!((r.times()[k] - t).abs() < 1e-9);
                for i in 0..ss.n_outputs() {
                    let e = (r.output(i)[k] - want[(j, i)]).abs() / scale;
                    worst = worst.max(e);
                    assert!(e < 1e-9, "system {s} {key} output {i} t={t}: {e:e}");
                }
            }
        }
    }
    println!("worst relative error against the matrix exponential: {worst:e}");
}

/// `step_info` against python-control's on the same grid. python-control snaps to samples,
/// we interpolate: times agree within one step h, values within the change of the signal over
/// one step (max |Δy| over the run), sample-based values (settling min/max, steady state) to
/// the RK4 error.
#[test]
fn step_info_matches_python_control_within_one_step() {
    let d = data();
    let h = d["h"].as_f64().unwrap();
    let t_end = d["t_end"].as_f64().unwrap();
    let sim = Rk4::new(h).unwrap();
    for (s, sys) in d["systems"].as_array().unwrap().iter().enumerate() {
        let c = matrix(&sys["c"]);
        let b = matrix(&sys["b"]);
        let ss = StateSpace::new(
            matrix(&sys["a"]),
            b.clone(),
            c.clone(),
            DMatrix::zeros(c.nrows(), b.ncols()),
        )
        .unwrap();
        let r = sim.step_response(&ss, 0, t_end).unwrap();
        // python-control's step_info(y, T) of the bare signal (tests/data/gen_sim.py): the
        // last sample is the steady state, as StepInfo::from_signal without y_final takes it
        let info =
            dynsys::sim::StepInfo::from_signal(r.times(), r.output(0), None, &Default::default())
                .unwrap();
        let pc = &sys["step_info"];
        let get = |k: &str| pc[k].as_f64().unwrap();
        let y = r.output(0);
        let dy = y
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        let yss = info.steady_state;
        let close = |name: &str, ours: f64, theirs: f64, tol: f64| {
            assert!(
                (ours - theirs).abs() <= tol,
                "system {s} {name}: ours {ours}, python-control {theirs}, tol {tol:e}"
            );
        };
        let tol_t = h * (1.0 + 1e-9);
        close("RiseTime", info.rise_time, get("RiseTime"), tol_t);
        close(
            "SettlingTime",
            info.settling_time,
            get("SettlingTime"),
            tol_t,
        );
        close("PeakTime", info.peak_time, get("PeakTime"), tol_t);
        close("Peak", info.peak, get("Peak"), dy + 1e-9);
        let pct = 100.0 * (dy + 1e-9) / yss.abs();
        close("Overshoot", info.overshoot, get("Overshoot"), pct);
        close("Undershoot", info.undershoot, get("Undershoot"), pct);
        close("SettlingMin", info.settling_min, get("SettlingMin"), 1e-8);
        close("SettlingMax", info.settling_max, get("SettlingMax"), 1e-8);
        close("SteadyStateValue", yss, get("SteadyStateValue"), 1e-8);
    }
}
