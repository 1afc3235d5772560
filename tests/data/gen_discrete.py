#!/usr/bin/env python3
"""Reference data for sampled time in dynsys (tests/discrete/): c2d of 36 systems by every
method, discrete analysis, discrete time responses, and exact solutions for the zero- and
first-order-hold steppers.

Run from the repository root:  python3 tests/data/gen_discrete.py
It rewrites tests/data/discrete.json (seeded, deterministic for fixed library versions, which
are recorded in the file).  Needs python-control 0.10.2, slycot, scipy, numpy and mpmath.

Sources of truth
----------------
* Sampled state-space models: python-control 0.10.2 `StateSpace.sample(Ts, method, alpha,
  prewarp_frequency)` (scipy.signal.cont2discrete underneath) for zoh, foh, tustin (bilinear),
  tustin with prewarping, impulse invariance (D = 0 only, as scipy requires), euler,
  backward_diff and gbt (alpha = 0.3).  Next to the zero-order hold, Phi = e^{A Ts} and
  Gamma = int_0^Ts e^{A s} ds B computed by mpmath with 40 digits (`zoh_mp`), so the test can
  say how close both scipy and dynsys are to the exact values.
* Sampled transfer functions (SISO systems): python-control's `TransferFunction.sample`
  (`num_control`, `den_control`), and the same sampling done in 40-digit arithmetic (mpmath)
  from the doubles of the continuous model: scipy's cont2discrete formulas on the controllable
  canonical realisation scipy's tf2ss builds (the one dynsys builds), then the transfer
  function by Faddeev-LeVerrier (`num_mp`, `den_mp`).  python-control's own tf.sample goes
  through scipy's ss2tf, which loses digits when a fast-sampled numerator is small against
  the denominator; the script prints by how much (4e-6 on the stiff system at Ts = 1e-5).
* Matched pole-zero mapping: python-control's `_c2d_matched` (through tf.sample(method=
  'matched')) and the same algorithm in 40 digits (mpmath polyroots: numpy's roots of the
  triple pole (s + 1)^3 are good to 1e-5 only), only where it is defined (no poles or zeros at
  s = 0: python-control's gain is NaN there; dynsys matches the low-frequency asymptote
  instead, tested in closed form).
* Discrete analysis of the zoh-sampled models: poles, python-control's `damp` (wn, zeta via
  ln z / Ts), dc gain (G(1)), frequency response on z = e^{j w Ts} up to Nyquist, and the
  frequency response of the zero-order hold in 40 digits (`freq_mp`): python-control
  evaluates the unbalanced realisation and loses digits on the badly scaled models.
* Discrete time responses: python-control's step_response, impulse_response (u[0] = 1/Ts)
  and forced_response (seeded random input and initial state) of several sampled models.
* Steppers: exact solutions of continuous models (scipy expm of augmented matrices, one
  exponential per sample time, no stepping): a dc motor with La = 0.2 mH (electrical pole
  near -1e4 1/s, RK4 unstable at h = 1 ms) under a unit step (zero-order hold exact), and the
  fin servo's forward path under the ramp u = t and a piecewise-linear signal (first-order hold
  exact).

Complex numbers are [re, im]; polynomials highest power first; matrices lists of rows;
non-finite numbers the strings "nan", "inf", "-inf".
"""

import json
import os
import sys
import warnings

import control
import mpmath
import numpy as np
import scipy
import scipy.linalg
import scipy.signal

warnings.simplefilter("ignore")
SEED = 20261215
rng = np.random.default_rng(SEED)
mpmath.mp.dps = 40


# ---------------------------------------------------------------------------- helpers
def cplx(z):
    z = complex(z)
    return [float(z.real), float(z.imag)]


def mat(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    return [[float(v) for v in row] for row in m]


def normwise(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    k = max(len(x), len(y))
    x = np.concatenate([np.zeros(k - len(x)), x])
    y = np.concatenate([np.zeros(k - len(y)), y])
    return float(np.linalg.norm(x - y) / max(np.linalg.norm(y), 1e-300))


def monic(num, den):
    num, den = np.atleast_1d(np.asarray(num, float)), np.atleast_1d(np.asarray(den, float))
    num = np.trim_zeros(num, "f") if np.any(num) else np.array([0.0])
    return num / den[0], den / den[0]


def ssrand(n, m, p, with_d):
    a = rng.standard_normal((n, n))
    shift = max(np.linalg.eigvals(a).real) + rng.uniform(0.3, 1.0)
    a = a - shift * np.eye(n)
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((p, n))
    d = rng.standard_normal((p, m)) if with_d else np.zeros((p, m))
    return a, b, c, d


def expm_mp(m):
    mm = mpmath.matrix(m.tolist())
    return mpmath.expm(mm)


def zoh_mp(a, b, ts):
    """Phi and Gamma of the zero-order hold in 40 digits (as mpmath matrices)."""
    n, m = a.shape[0], b.shape[1]
    em = mpmath.zeros(n + m, n + m)
    for i in range(n):
        for j in range(n):
            em[i, j] = mpmath.mpf(float(a[i, j])) * mpmath.mpf(ts)
        for j in range(m):
            em[i, n + j] = mpmath.mpf(float(b[i, j])) * mpmath.mpf(ts)
    e = mpmath.expm(em)
    return e[:n, :n], e[:n, n:]


def freq_mp(phi, gam, c, d, ts, w):
    """C (zI - Phi)^-1 Gamma + D at z = e^{j w Ts}, 40 digits: [output][input][frequency]."""
    n = phi.rows
    p, m = c.shape[0], d.shape[1]
    C = mpmath.matrix(c.tolist()) if n else None
    out = [[[None] * len(w) for _ in range(m)] for _ in range(p)]
    for k, wk in enumerate(w):
        z = mpmath.exp(1j * mpmath.mpf(wk) * mpmath.mpf(ts))
        if n:
            x = mpmath.inverse(z * mpmath.eye(n) - phi) * gam
            g = C * x
        for i in range(p):
            for j in range(m):
                v = (g[i, j] if n else 0) + mpmath.mpf(float(d[i, j]))
                out[i][j][k] = cplx(complex(v))
    return out


def charpoly_mp(m):
    """det(sI - M) in mpmath arithmetic (Faddeev-LeVerrier), highest power first."""
    n = m.rows
    coeffs = [mpmath.mpf(1)]
    mk = mpmath.eye(n)
    for k in range(1, n + 1):
        am = m * mk
        ck = -sum(am[i, i] for i in range(n)) / k
        coeffs.append(ck)
        mk = am + ck * mpmath.eye(n)
    return coeffs


def sampled_mp(a, b, c, d, ts, method, omega):
    """The sampled (SISO) model by `method` in 40-digit arithmetic, from the doubles of the
    continuous model (the formulas of scipy's cont2discrete), and its transfer function."""
    n = a.shape[0]
    A, B, C, D = (mpmath.matrix(x.tolist()) for x in (a, b, c, d))
    T = mpmath.mpf(ts)
    eye = mpmath.eye(n)
    if method == "zoh":
        em = mpmath.zeros(n + 1, n + 1)
        em[:n, :n] = A * T
        em[:n, n] = B * T
        e = mpmath.expm(em)
        ad, bd, cd, dd = e[:n, :n], e[:n, n], C, D
    elif method == "foh":
        em = mpmath.zeros(n + 2, n + 2)
        em[:n, :n] = A * T
        em[:n, n] = B * T
        em[n, n + 1] = 1
        e = mpmath.expm(em)
        ms11, ms12, ms13 = e[:n, :n], e[:n, n], e[:n, n + 1]
        ad, bd, cd, dd = ms11, ms12 - ms13 + ms11 * ms13, C, D + C * ms13
    elif method == "impulse":
        ad = mpmath.expm(A * T)
        bd, cd, dd = ad * B * T, C, C * B * T
    else:
        alpha = {"tustin": 0.5, "prewarp": 0.5, "euler": 0, "backward_diff": 1, "gbt": GBT_ALPHA}[method]
        alpha = mpmath.mpf(alpha)
        if method == "prewarp":
            w = mpmath.mpf(omega)
            T = 2 * mpmath.tan(w * T / 2) / w
        inv = mpmath.inverse(eye - alpha * T * A)
        ad = inv * (eye + (1 - alpha) * T * A)
        bd = inv * B * T
        cd = C * inv
        dd = D + alpha * (C * bd)
    # transfer function: N = det(zI - A + b c) + (d - 1) det(zI - A)
    p0 = charpoly_mp(ad)
    p1 = charpoly_mp(ad - bd * cd)
    dv = dd[0, 0]
    num = [p1[k] + (dv - 1) * p0[k] for k in range(n + 1)]
    scale = max(abs(x) for x in num)
    # exact structural zeros come out at the 1e-35 level: they are zeros
    num = [x if abs(x) > mpmath.mpf(10) ** -30 * scale else mpmath.mpf(0) for x in num]
    while len(num) > 1 and num[0] == 0:
        num = num[1:]
    return [float(x) for x in num], [float(x) for x in p0]


def matched_mp(num, den, ts):
    """python-control's _c2d_matched in 40-digit arithmetic: roots by mpmath's polyroots
    (numpy's roots of a triple pole are good to 1e-5 only), z = e^{s Ts}, the gain so that the
    dc gains agree."""
    def roots(c):
        c = [mpmath.mpf(x) for x in c]
        while len(c) > 1 and c[0] == 0:
            c = c[1:]
        if len(c) == 1:
            return [], c[0]
        return mpmath.polyroots(c, maxsteps=500, extraprec=400), c[0]

    zs, kn = roots(num)
    ps, kd = roots(den)
    T = mpmath.mpf(ts)
    zz = [mpmath.exp(z * T) for z in zs]
    zp = [mpmath.exp(p * T) for p in ps]
    dc = (kn * mpmath.fprod([-z for z in zs])) / (kd * mpmath.fprod([-p for p in ps]))
    zgain = mpmath.fprod([1 - z for z in zz]) / mpmath.fprod([1 - p for p in zp])
    gain = mpmath.re(dc / zgain)

    def poly(r):
        c = [mpmath.mpc(1)]
        for x in r:
            c = [a - x * b for a, b in zip(c + [0], [0] + c)]
        return [float(mpmath.re(v)) for v in c]

    return [gain * v for v in poly(zz)], poly(zp)


# ---------------------------------------------------------------------------- systems
def from_tf(num, den):
    a, b, c, d = scipy.signal.tf2ss(num, den)
    return np.atleast_2d(a), np.atleast_2d(b), np.atleast_2d(c), np.atleast_2d(d)


SISO_TF = [
    ("lag", [1.0], [1.0, 1.0]),
    ("fast_lag", [1000.0], [1.0, 1000.0]),
    ("integrator", [1.0], [1.0, 0.0]),
    ("double_integrator", [1.0], [1.0, 0.0, 0.0]),
    ("triple_integrator", [2.0], [1.0, 0.0, 0.0, 0.0]),
    ("integrator_and_lag", [1.0], [1.0, 2.0, 0.0]),
    ("complex_pair", [4.0], [1.0, 1.2, 4.0]),
    ("lightly_damped", [100.0], [1.0, 0.2, 100.0]),
    ("undamped_oscillator", [1.0], [1.0, 0.0, 25.0]),
    ("non_minimum_phase", [-1.0, 1.0], [1.0, 1.0, 1.0]),
    ("biproper", [1.0, 3.0], [1.0, 1.0]),
    ("lead", [10.0, 10.0], [1.0, 100.0]),
    ("triple_pole", [1.0], [1.0, 3.0, 3.0, 1.0]),
    ("unstable", [1.0], [1.0, -1.0]),
    ("fin_servo_closed_loop", [4500.0], [1.0, 361.2, 4500.0]),
    ("fin_servo_forward", [4500.0], [1.0, 361.2, 0.0]),
    ("pi_controller_loop", [1.0, 2.0, 1.0], [1.0, 10.0, 0.0]),
    ("zero_at_origin", [1.0, 0.0], [1.0, 3.0, 2.0]),
    ("notch", [1.0, 0.0, 1.0], [1.0, 0.5, 1.0]),
    ("stiff", [1.0], [1.0, 10001.0, 10000.0]),
    ("sixth_order", None, None),  # filled from poles below
]
# sixth order: poles -0.5, -1 +- 2j, -3, -4 +- 0.5j, zeros -2, 1.5
p6 = np.poly([-0.5, -1 + 2j, -1 - 2j, -3, -4 + 0.5j, -4 - 0.5j]).real
z6 = 3.0 * np.poly([-2.0, 1.5]).real
SISO_TF[-1] = ("sixth_order", list(z6), list(p6))


def dc_motor(ra, la, ki, kb, jm, bm):
    """(4-208): states (ia, wm, theta), inputs (ea, TL)."""
    a = np.array([[-ra / la, -kb / la, 0.0], [ki / jm, -bm / jm, 0.0], [0.0, 1.0, 0.0]])
    b = np.array([[1.0 / la, 0.0], [0.0, -1.0 / jm], [0.0, 0.0]])
    return a, b


SS = []
a, b = dc_motor(2.0, 1e-3, 0.05, 0.05, 2e-5, 1e-5)  # the library's DcMotorParams::default()
SS.append(("dc_motor_mimo", a, b, np.eye(3), np.zeros((3, 2))))
SS.append(("dc_motor_angle", a, b[:, :1], np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 1))))
SS.append(("random_3x2x2", *ssrand(3, 2, 2, True)))
SS.append(("random_4x2x3", *ssrand(4, 2, 3, False)))
SS.append(("random_5x3x2", *ssrand(5, 3, 2, True)))
# badly scaled: a random stable system in coordinates T = diag(1, 1e4, 1e-3, 1e2)
a4, b4, c4, d4 = ssrand(4, 1, 1, False)
t = np.diag([1.0, 1e4, 1e-3, 1e2])
ti = np.linalg.inv(t)
SS.append(("badly_scaled_random", ti @ a4 @ t, ti @ b4, c4 @ t, d4))
# (s + 3) / ((s + 1)(s + 2000)) with states scaled by diag(1, 1e7) (as ss.rs' own test)
a2, b2, c2, d2 = from_tf([1.0, 3.0], [1.0, 2001.0, 2000.0])
t = np.diag([1.0, 1e7])
ti = np.diag([1.0, 1e-7])
SS.append(("badly_scaled_two_rates", ti @ a2 @ t, ti @ b2, c2 @ t, d2))
SS.append((
    "mimo_integrators",
    np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -2.0]]),
    np.array([[0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]),
    np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    np.zeros((2, 2)),
))
SS.append((
    "mimo_complex_pair",
    np.array([[-0.1, 5.0, 0.0], [-5.0, -0.1, 0.0], [0.0, 0.0, -1.0]]),
    np.array([[1.0, 0.0], [0.0, 1.0], [1.0, -1.0]]),
    np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 0.0]]),
    np.array([[0.0, 0.1], [0.0, 0.0]]),
))
# maglev ball linearised at its equilibrium (unstable), y0 = 0.01, i0 = sqrt(M g y0)
SS.append((
    "maglev_linearised",
    np.array([[0.0, 1.0, 0.0], [1962.0, 0.0, -62.64], [0.0, 0.0, -100.0]]),
    np.array([[0.0], [0.0], [100.0]]),
    np.array([[1.0, 0.0, 0.0]]),
    np.zeros((1, 1)),
))
SS.append((
    "pendulum_linear",
    np.array([[0.0, 1.0], [-9.81, -0.1]]),
    np.array([[0.0], [1.0]]),
    np.array([[1.0, 0.0]]),
    np.zeros((1, 1)),
))
# quarter car (Example 4-11-3 style): states (zs - zu, zs', zu - zr, zu'), input road speed
ms, mu, ks, kt, bs = 250.0, 40.0, 16000.0, 160000.0, 1000.0
SS.append((
    "quarter_car",
    np.array([
        [0.0, 1.0, 0.0, -1.0],
        [-ks / ms, -bs / ms, 0.0, bs / ms],
        [0.0, 0.0, 0.0, 1.0],
        [ks / mu, bs / mu, -kt / mu, -bs / mu],
    ]),
    np.array([[0.0], [0.0], [-1.0], [0.0]]),
    np.array([[1.0, 0.0, 0.0, 0.0], [-ks / ms, -bs / ms, 0.0, bs / ms]]),
    np.zeros((2, 1)),
))
SS.append(("random_6x1x1_with_d", *ssrand(6, 1, 1, True)))
SS.append(("random_2x1x2", *ssrand(2, 1, 2, False)))
SS.append(("random_8x2x2", *ssrand(8, 2, 2, False)))

METHODS = ["zoh", "foh", "tustin", "prewarp", "impulse", "euler", "backward_diff", "gbt"]
GBT_ALPHA = 0.3


def sample_times(a):
    lam = np.abs(np.linalg.eigvals(a)) if a.shape[0] else np.array([])
    lam = lam[lam > 1e-12]
    wmax = float(lam.max()) if lam.size else 1.0
    # 10 and 1 samples per 1/wmax: |Im s| Ts <= 1 < pi, so d2c recovers the model
    return [0.1 / wmax, 1.0 / wmax]


def sample_ss(csys, ts, method):
    if method == "prewarp":
        return csys.sample(ts, method="bilinear", prewarp_frequency=prewarp_w(ts))
    if method == "gbt":
        return csys.sample(ts, method="gbt", alpha=GBT_ALPHA)
    if method == "tustin":
        return csys.sample(ts, method="bilinear")
    return csys.sample(ts, method=method)


def prewarp_w(ts):
    return 0.3 * np.pi / ts


systems = []
worst_tf_control = (0.0, "")
for name, num, den in SISO_TF:
    a, b, c, d = from_tf(num, den)
    systems.append(dict(name=name, kind="tf", num=num, den=den, a=a, b=b, c=c, d=d))
for name, a, b, c, d in SS:
    systems.append(dict(name=name, kind="ss", a=a, b=b, c=c, d=d))

out_systems = []
for s in systems:
    a, b, c, d = s["a"], s["b"], s["c"], s["d"]
    csys = control.ss(a, b, c, d)
    siso = b.shape[1] == 1 and c.shape[0] == 1
    entry = dict(name=s["name"], a=mat(a), b=mat(b), c=mat(c), d=mat(d), cases=[])
    if s["kind"] == "tf":
        entry["num"] = [float(x) for x in s["num"]]
        entry["den"] = [float(x) for x in s["den"]]
    for ts in sample_times(a):
        case = dict(ts=ts, prewarp=prewarp_w(ts), ss={}, tf={})
        phi_mp, gam_mp = zoh_mp(a, b, ts)
        case["zoh_mp"] = dict(
            a=[[float(phi_mp[i, j]) for j in range(a.shape[0])] for i in range(a.shape[0])],
            b=[[float(gam_mp[i, j]) for j in range(b.shape[1])] for i in range(a.shape[0])],
        )
        for method in METHODS:
            if method == "impulse" and np.any(d != 0):
                continue
            try:
                sd = sample_ss(csys, ts, method)
            except np.linalg.LinAlgError as err:
                # e.g. backward_diff of the pole s = 1 at Ts = 1: I - Ts A is singular
                case["ss"][method] = dict(error=str(err))
                continue
            case["ss"][method] = dict(a=mat(sd.A), b=mat(sd.B), c=mat(sd.C), d=mat(sd.D))
            if siso and s["kind"] == "tf":
                tfc = control.tf(s["num"], s["den"])
                if method == "prewarp":
                    gd = tfc.sample(ts, method="bilinear", prewarp_frequency=prewarp_w(ts))
                elif method == "gbt":
                    gd = tfc.sample(ts, method="gbt", alpha=GBT_ALPHA)
                elif method == "tustin":
                    gd = tfc.sample(ts, method="bilinear")
                else:
                    gd = tfc.sample(ts, method=method)
                nc, dc = monic(gd.num[0][0], gd.den[0][0])
                nm, dm = monic(*sampled_mp(a, b, c, d, ts, method, prewarp_w(ts)))
                e = max(normwise(nc, nm), normwise(dc, dm))
                if e > worst_tf_control[0]:
                    worst_tf_control = (e, f"{s['name']} {method} Ts={ts:g}")
                case["tf"][method] = dict(
                    num_control=list(nc), den_control=list(dc), num_mp=list(nm), den_mp=list(dm)
                )
        if siso and s["kind"] == "tf":
            has_origin = np.any(np.abs(np.roots(s["den"])) == 0) or (
                len(np.atleast_1d(s["num"])) > 1 and s["num"][-1] == 0.0
            )
            if not has_origin:
                gd = control.tf(s["num"], s["den"]).sample(ts, method="matched")
                nc, dc = monic(gd.num[0][0], gd.den[0][0])
                nm, dm = monic(*matched_mp(s["num"], s["den"], ts))
                case["tf"]["matched"] = dict(
                    num_control=list(nc), den_control=list(dc), num_mp=list(nm), den_mp=list(dm)
                )
        # analysis of the zoh model
        sd = csys.sample(ts, method="zoh")
        wn, zeta, poles = sd.damp()
        order = np.lexsort((np.imag(poles), np.real(poles)))
        nyq = np.pi / ts
        w = [0.01 * nyq, 0.1 * nyq, 0.5 * nyq, 0.9 * nyq, nyq]
        fr = sd.frequency_response(w)
        resp = np.asarray(fr.complex).reshape(sd.noutputs, sd.ninputs, len(w))
        with np.errstate(all="ignore"):
            dcg = np.atleast_2d(sd.dcgain())
        case["analysis"] = dict(
            poles=[cplx(poles[i]) for i in order],
            wn=[float(wn[i]) for i in order],
            zeta=[float(zeta[i]) for i in order],
            dc_gain=[[float(v) for v in row] for row in dcg],
            w=w,
            freq=[[[cplx(resp[i, j, k]) for k in range(len(w))] for j in range(sd.ninputs)]
                  for i in range(sd.noutputs)],
            stable=bool(np.all(np.abs(poles) < 1.0)),
            freq_mp=freq_mp(phi_mp, gam_mp, c, d, ts, w),
        )
        entry["cases"].append(case)
    out_systems.append(entry)

print(f"{len(out_systems)} systems, {sum(len(s['cases']) for s in out_systems)} (system, Ts) cases")
print(f"python-control's own tf.sample vs the 40-digit transfer function: worst "
      f"{worst_tf_control[0]:.2e} ({worst_tf_control[1]})")

# ---------------------------------------------------------------------------- responses
N = 60
resp_cases = []
for name in ["lag", "complex_pair", "non_minimum_phase", "biproper", "dc_motor_mimo",
             "random_3x2x2", "mimo_complex_pair", "quarter_car", "integrator_and_lag"]:
    s = next(x for x in systems if x["name"] == name)
    ts = sample_times(s["a"])[1]
    sd = control.ss(s["a"], s["b"], s["c"], s["d"]).sample(ts, method="zoh")
    T = np.arange(N + 1) * ts
    m, p, n = sd.ninputs, sd.noutputs, sd.nstates
    step, impulse = [], []
    for j in range(m):
        r = control.step_response(sd, T=T, input=j, squeeze=False)
        step.append(mat(np.asarray(r.outputs).reshape(p, -1)))
        r = control.impulse_response(sd, T=T, input=j, squeeze=False)
        impulse.append(mat(np.asarray(r.outputs).reshape(p, -1)))
    u = rng.standard_normal((m, N + 1))
    x0 = rng.standard_normal(n)
    r = control.forced_response(sd, T=T, U=u, X0=x0, squeeze=False)
    resp_cases.append(dict(
        name=name, ts=ts, a=mat(sd.A), b=mat(sd.B), c=mat(sd.C), d=mat(sd.D),
        step=step, impulse=impulse, u=mat(u), x0=list(x0),
        forced_y=mat(np.asarray(r.outputs).reshape(p, -1)),
        forced_x=mat(np.asarray(r.states).reshape(n, -1)),
    ))

# ---------------------------------------------------------------------------- steppers
# dc motor with La = 0.2 mH (electrical pole about -1e4 1/s): exact unit-step response
a, b = dc_motor(2.0, 2e-4, 0.05, 0.05, 2e-5, 1e-5)
b = b[:, :1]
c = np.array([[0.0, 1.0, 0.0]])  # speed
h = 1e-3
n_steps = 200
em = np.zeros((4, 4))
em[:3, :3] = a
em[:3, 3:] = b
step_x = []
for k in range(n_steps + 1):
    e = scipy.linalg.expm(em * (k * h))
    step_x.append(list(e[:3, 3]))
stiff_motor = dict(
    a=mat(a), b=mat(b), c=mat(c), d=[[0.0]], h=h, n_steps=n_steps,
    eig=[cplx(z) for z in np.linalg.eigvals(a)], x=step_x,
)

# fin servo forward path (La neglected) 4500 / (s (s + 361.2)) under u = t: exact, with the
# ramp generator appended (z1' = z2, z2' = 0, u = z1, z1(0) = 0, z2(0) = 1)
a, b, c, d = from_tf([4500.0], [1.0, 361.2, 0.0])
n = a.shape[0]
em = np.zeros((n + 2, n + 2))
em[:n, :n] = a
em[:n, n:n + 1] = b
em[n, n + 1] = 1.0
z0 = np.zeros(n + 2)
z0[n + 1] = 1.0
h = 2e-3
ramp_x = []
for k in range(101):
    ramp_x.append(list((scipy.linalg.expm(em * (k * h)) @ z0)[:n]))
# a piecewise-linear input through the knots (t_i, v_i) on the grid of h: exact piece by piece
knots_t = [0.0, 0.02, 0.05, 0.08, 0.12, 0.2]
knots_v = [0.0, 1.0, 1.0, -0.5, 0.3, 0.3]
pl_x = []
x = np.zeros(n)
t_grid = np.arange(101) * h
pl_x.append(list(x))
for k in range(100):
    t0, t1 = t_grid[k], t_grid[k + 1]
    u0 = np.interp(t0, knots_t, knots_v)
    u1 = np.interp(t1, knots_t, knots_v)
    slope = (u1 - u0) / h
    # x' = A x + B (u0 + slope tau): augmented [x; w; s] with w' = s, s' = 0
    em = np.zeros((n + 2, n + 2))
    em[:n, :n] = a
    em[:n, n:n + 1] = b
    em[n, n + 1] = 1.0
    z = np.concatenate([x, [u0, slope]])
    x = (scipy.linalg.expm(em * h) @ z)[:n]
    pl_x.append(list(x))
fin_servo_foh = dict(
    a=mat(a), b=mat(b), c=mat(c), d=mat(d), h=h, n_steps=100, ramp_x=ramp_x,
    knots_t=knots_t, knots_v=knots_v, pl_x=pl_x,
)

data = dict(
    versions=dict(
        python_control=control.__version__, scipy=scipy.__version__, numpy=np.__version__,
        mpmath=mpmath.__version__, slycot=__import__("slycot").__version__,
        python=sys.version.split()[0],
    ),
    seed=SEED,
    gbt_alpha=GBT_ALPHA,
    systems=out_systems,
    responses=resp_cases,
    stiff_motor=stiff_motor,
    fin_servo_foh=fin_servo_foh,
)


def finite_json(v):
    """JSON has no NaN or infinity: write them as the strings "nan", "inf", "-inf"."""
    if isinstance(v, float) and not np.isfinite(v):
        return "nan" if np.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, dict):
        return {k: finite_json(x) for k, x in v.items()}
    if isinstance(v, list):
        return [finite_json(x) for x in v]
    return v


data = finite_json(data)
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "discrete.json")
with open(path, "w") as f:
    json.dump(data, f, separators=(",", ":"), allow_nan=False)
print(f"wrote {path} ({os.path.getsize(path) // 1024} kB)")
