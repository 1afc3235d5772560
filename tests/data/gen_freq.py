#!/usr/bin/env python3
"""Reference data for the frequency-domain tests of dynsys (tests/control/freq_*.rs).

Run from the repository root:  python3 tests/data/gen_freq.py
It rewrites tests/data/freq_reference.json (deterministic: nothing is drawn at random).
Needs python-control 0.10.2, slycot, scipy, numpy and mpmath
(pip install control==0.10.2 slycot scipy mpmath).

Two kinds of reference, side by side:

* "pc": what python-control 0.10.2 returns (stability_margins, frequency_response, linfnorm
  (slycot ab13dd), norm(sys, 2) (slycot ab13bd), bandwidth, nyquist_response, root_locus_map,
  feedback).  Its margins come from np.roots of squared polynomials, its bandwidth from a
  bisection with an absolute tolerance, its FRD margins (used for delays, which it has no exact
  model of) from a grid: where it is off, the next kind shows by how much.
* "exact": the same quantities by another route, in 60-digit arithmetic (mpmath): the real
  roots of the same polynomials by mpmath.polyroots, each polished by mpmath.findroot on the
  frequency response itself; for delays the exact e^{-jwT} (gain crossovers are the delay-free
  ones, phase crossovers and the distance to -1 by findroot from a dense bracket); peaks as
  roots of the derivative of |G(jw)|^2; breakaway points as roots of N D' - N' D.  Every float
  coefficient is an exact binary number, so these are the exact values for the stored
  coefficients, rounded once.

Test systems cite where they come from: python-control's control/tests/margin_test.py (the
`tsys` fixture and Bavafi-Toosi's "tricky systems", J. Control Syst. Eng. 3(1), 2015),
nyquist_test.py (Feedback Systems examples), sysnorm_test.py (a MIMO system with MATLAB's
norms), MATLAB's allmargin documentation example, and the chapter's fin servo (4-306, 4-S-2).

Floats are written as repr strings (parsed correctly rounded on the Rust side); complex numbers
as [re, im].
"""

import json
import math
import os
import warnings
from fractions import Fraction

import control as ct
import mpmath as mp
import numpy as np
import scipy
import scipy.linalg
import slycot

warnings.filterwarnings("ignore")
mp.mp.dps = 60
OUT = os.path.join(os.path.dirname(__file__), "freq_reference.json")


def r(x):
    """A float as its repr string (inf and nan as 'inf', 'nan')."""
    return repr(float(x))


def c(z):
    z = complex(z)
    return [r(z.real), r(z.imag)]


def rl(xs):
    return [r(x) for x in np.atleast_1d(xs)]


# ------------------------------------------------------------------------- fin servo
# chapter's numbers (Example 4-11-1): Jt = Jm + N^2 JL, Bt = Bm + N^2 BL
KS, K1, K2, KT, RA, LA, KI, KB, JM, JL, BM, BL, N = (
    1.0, 10.0, 0.5, 0.0, 5.0, 0.003, 9.0, 0.0636, 0.0001, 0.01, 0.005, 1.0, 0.1)
JT = JM + N * N * JL
BT = BM + N * N * BL
# forward path (4-306) per unit preamplifier gain K
FIN3_NUM = [KS * K1 * KI * N]
FIN3_DEN = [LA * JT, RA * JT + LA * BT + K1 * K2 * JT, RA * BT + K1 * K2 * BT + KI * KB, 0.0]
# La neglected (4-S-1), normalised: 4500 / (s (s + 361.2))
J2 = RA * JT + K1 * K2 * JT
FIN2_NUM = [KS * K1 * KI * N / J2]
FIN2_DEN = [1.0, (RA * BT + K1 * K2 * BT + KI * KB) / J2, 0.0]


# ------------------------------------------------------------------------- exact helpers
def mpc_poly(coeffs, s):
    acc = mp.mpc(0)
    for a in coeffs:
        acc = acc * s + mp.mpf(a)
    return acc


def tf_eval(num, den, s):
    return mpc_poly(num, s) / mpc_poly(den, s)


def poly_jw(coeffs):
    """Re and Im of p(jw) as mp polynomials in w (highest power first)."""
    n = len(coeffs) - 1
    re = [mp.mpf(0)] * (n + 1)
    im = [mp.mpf(0)] * (n + 1)
    for i, a in enumerate(coeffs):
        k = n - i
        a = mp.mpf(a)
        if k % 4 == 0:
            re[i] = a
        elif k % 4 == 1:
            im[i] = a
        elif k % 4 == 2:
            re[i] = -a
        else:
            im[i] = -a
    return re, im


def pmul(a, b):
    out = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def padd(a, b, sign=1):
    n = max(len(a), len(b))
    out = [mp.mpf(0)] * n
    for i, x in enumerate(a):
        out[n - len(a) + i] += x
    for i, x in enumerate(b):
        out[n - len(b) + i] += sign * x
    return out


def pder(a):
    n = len(a) - 1
    return [a[i] * (n - i) for i in range(n)] or [mp.mpf(0)]


def real_roots(p, nonneg=True):
    """Real roots of an mp polynomial (leading zeros trimmed), high precision."""
    while len(p) > 1 and p[0] == 0:
        p = p[1:]
    if len(p) <= 1:
        return []
    roots = mp.polyroots(p, maxsteps=2000, extraprec=2000)
    out = []
    for z in roots:
        z = mp.mpc(z)
        if abs(z.imag) <= mp.mpf(10) ** -35 * max(1, abs(z)):
            x = z.real
            if not nonneg or x >= -mp.mpf(10) ** -40:
                out.append(abs(x) if nonneg else x)
    out = sorted(out)
    dedup = []
    for x in out:
        if not dedup or abs(x - dedup[-1]) > mp.mpf(10) ** -30 * max(1, abs(x)):
            dedup.append(x)
    return dedup


def exact_margins(num, den):
    """Every crossover of a rational loop, exact (see the module docstring)."""
    nr, ni = poly_jw(num)
    dr, di = poly_jw(den)
    L = lambda w: tf_eval(num, den, mp.mpc(0, w))
    # gain crossovers |N|^2 = |D|^2
    n2 = padd(pmul(nr, nr), pmul(ni, ni))
    d2 = padd(pmul(dr, dr), pmul(di, di))
    wgc = [w for w in real_roots(padd(n2, d2, -1)) if w > 0]
    wgc = [mp.findroot(lambda x: abs(L(x)) ** 2 - 1, w) for w in wgc]
    pm = [float((mp.degrees(mp.arg(L(w))) % 360) - 180) for w in wgc]
    # phase crossovers Im N conj(D) = 0, Re L <= 0
    q = padd(pmul(ni, dr), pmul(nr, di), -1)
    wpc, gm = [], []
    for w in real_roots(q):
        if mpc_poly(den, mp.mpc(0, w)) == 0:
            continue  # a pole on the axis: the phase jumps, no crossing of finite points
        if w > 0:
            w = mp.findroot(lambda x: mp.im(L(x)), w)
        v = L(w)
        if not mp.isfinite(v.real) or abs(v) > mp.mpf(10) ** 30:
            continue
        if v.real <= 0:
            wpc.append(w)
            gm.append(mp.inf if v == 0 else 1 / abs(v))
    # distance to -1: stationary points of |N + D|^2 / |D|^2, and the ends
    sr, si = padd(nr, dr), padd(ni, di)
    s2 = padd(pmul(sr, sr), pmul(si, si))
    stat = padd(pmul(pder(s2), d2), pmul(s2, pder(d2)), -1)
    dist = lambda w: abs(1 + L(w))
    cands = []
    for w in real_roots(stat):
        if w > 0:
            cands.append((dist(w), w))
    v0 = L(mp.mpf(0)) if mpc_poly(den, 0) != 0 else None
    if v0 is not None:
        cands.append((abs(1 + v0), mp.mpf(0)))
    deg_n, deg_d = len(num) - 1, len(den) - 1
    while deg_n > 0 and num[len(num) - 1 - deg_n] == 0:
        deg_n -= 1
    if deg_n < deg_d:
        cands.append((mp.mpf(1), mp.inf))
    elif deg_n == deg_d:
        cands.append((abs(1 + mp.mpf(num[len(num) - 1 - deg_n]) / mp.mpf(den[0])), mp.inf))
    sm, wms = min(cands, key=lambda t: t[0])
    # closed-loop stability: roots of D + N
    cl = padd([mp.mpf(a) for a in den], [mp.mpf(a) for a in num])
    while len(cl) > 1 and cl[0] == 0:
        cl = cl[1:]
    stable = all(mp.re(z) < 0 for z in mp.polyroots(cl, maxsteps=2000, extraprec=2000)) \
        if len(cl) > 1 else True
    return {
        "wgc": rl([float(w) for w in wgc]), "pm": rl(pm),
        "wpc": rl([float(w) for w in wpc]), "gm": rl([float(g) for g in gm]),
        "sm": r(float(sm)), "wms": r(float(wms)), "stable": bool(stable),
    }


def pc_margins(sys):
    gm, pm, sm, wpc, wgc, wms = ct.stability_margins(sys)
    all_ = ct.stability_margins(sys, returnall=True)
    return {"gm": r(gm), "pm": r(pm), "sm": r(sm), "wpc": r(wpc), "wgc": r(wgc), "wms": r(wms),
            "all": {k: rl(v) for k, v in zip(["gm", "pm", "sm", "wpc", "wgc", "wms"], all_)}}


def ss_to_tf_exact(a, b, cc, d):
    """SISO (A, B, C, D) with small entries to (num, den) exactly: det(sI - A) by
    Faddeev-LeVerrier in rationals, N = det(sI - A + B C) - det(sI - A) + D det(sI - A)."""
    def charpoly(m):
        n = len(m)
        coeffs = [Fraction(1)]
        mk = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
        for k in range(1, n + 1):
            am = [[sum(m[i][l] * mk[l][j] for l in range(n)) for j in range(n)] for i in range(n)]
            ck = -sum(am[i][i] for i in range(n)) / k
            coeffs.append(ck)
            mk = [[am[i][j] + (ck if i == j else 0) for j in range(n)] for i in range(n)]
        return coeffs
    fa = [[Fraction(x) for x in row] for row in a]
    n = len(fa)
    abc = [[fa[i][j] - Fraction(b[i][0]) * Fraction(cc[0][j]) for j in range(n)] for i in range(n)]
    den = charpoly(fa)
    num = [x - y + Fraction(d[0][0]) * y for x, y in zip(charpoly(abc), den)]
    return [float(x) for x in num], [float(x) for x in den]


# ------------------------------------------------------------------------- margins
s = ct.tf('s')
MARGIN_CASES = [
    # name, num, den, source
    ("matlab_allmargin", [25.0], [1.0, 10.0, 10.0, 10.0], "MATLAB allmargin documentation"),
    ("pc_tsys_1", [1.0, 2.0], [1.0, 2.0, 3.0], "python-control margin_test.py tsys"),
    ("pc_tsys_2", [1.0], [1.0, 2.0, 3.0, 4.0], "python-control margin_test.py tsys"),
    ("pc_tsys_4", None, None, "python-control margin_test.py tsys (8.75 (4s^2+0.4s+1) ...)"),
    ("pc_tsys_6", [3.0, 30.0], [1.0, 2.0], "python-control margin_test.py tsys"),
    ("pc_tsys_7", None, None, "python-control margin_test.py tsys (0.01 (10 - s)/((2+s)(1+s)))"),
    ("typem1_K2", [2.0, 0.0], [1.0, 1.0], "Bavafi-Toosi typem1, K = 2 (margin_test.py)"),
    ("type0_K2", [2.0], [1.0, 3.0, 3.0, 1.0], "Bavafi-Toosi type0, K = 2"),
    ("type1", [1.0, 0.1], [1.0, 1.0, 0.0], "Bavafi-Toosi type1"),
    ("type2", [1.0, 0.1], [1.0, 1.0, 0.0, 0.0], "Bavafi-Toosi type2"),
    ("type3", [1.0, 0.2, 0.01], [1.0, 1.0, 0.0, 0.0, 0.0], "Bavafi-Toosi type3"),
    ("example21_K1000", None, None, "Bavafi-Toosi example21, K = 1000"),
    ("example23", None, None, "Bavafi-Toosi example23"),
    ("fin_servo_K100", [FIN3_NUM[0] * 100.0], FIN3_DEN, "fin servo forward path (4-306), K = 100"),
    ("fin_servo_K400", [FIN3_NUM[0] * 400.0], FIN3_DEN, "fin servo (4-306), K = 400: unstable"),
    ("fin_servo_reduced_K10", [FIN2_NUM[0] * 10.0], FIN2_DEN, "fin servo, La neglected (4-S-2)"),
    ("unstable_open_loop", [2.0, 2.0], [1.0, -1.0, 0.0], "2 (s + 1) / (s (s - 1))"),
    ("conditionally_stable", [100.0, 200.0, 100.0], [1.0, 0.0, 0.0, 0.0], None),
    ("resonance", [100.0, 100.0], [1.0, 0.2, 1.0, 0.0], "lightly damped pair, unstable loop"),
]


def case_tf(name):
    if name == "pc_tsys_4":
        return ((8.75 * (4 * s**2 + 0.4 * s + 1)) / ((100 * s + 1) * (s**2 + 0.22 * s + 1))
                / (s**2 / 10.**2 + 2 * 0.04 * s / 10. + 1))
    if name == "pc_tsys_7":
        return 0.01 * (10 - s) / (2 + s) / (1 + s)
    if name == "example21_K1000":
        return 1000 * 0.002 * (s + 0.02) * (s + 0.05) * (s + 5) * (s + 10) / (
            (s - 0.0005) * (s + 0.0001) * (s + 0.01) * (s + 0.2) * (s + 1) * (s + 100) ** 2)
    if name == "example23":
        return ((s + 0.1) ** 2 + 1) * (s - 0.1) / (((s + 0.1) ** 2 + 4) * (s + 1))
    raise KeyError(name)


def margins_data():
    out = []
    for name, num, den, src in MARGIN_CASES:
        g = ct.tf(num, den) if num is not None else case_tf(name)
        num = [float(x) for x in np.atleast_1d(g.num[0][0])]
        den = [float(x) for x in np.atleast_1d(g.den[0][0])]
        out.append({"name": name, "source": src, "num": rl(num), "den": rl(den),
                    "pc": pc_margins(ct.tf(num, den)), "exact": exact_margins(num, den)})
    # python-control's state-space case: A = [[1, 4], [3, 2]], B = [1; -4], C = [1, 0]
    a, b, cc, d = [[1., 4.], [3., 2.]], [[1.], [-4.]], [[1., 0.]], [[0.]]
    num, den = ss_to_tf_exact(a, b, cc, d)
    out.append({"name": "pc_tsys_3_ss", "source": "python-control margin_test.py tsys (StateSpace)",
                "A": [rl(x) for x in a], "B": [rl(x) for x in b], "C": [rl(x) for x in cc],
                "D": [rl(x) for x in d], "num": rl(num), "den": rl(den),
                "pc": pc_margins(ct.ss(a, b, cc, d)), "exact": exact_margins(num, den)})
    return out


# ------------------------------------------------------------------------- delayed loops
DELAY_CASES = [
    ("matlab_allmargin_T0.1", [25.0], [1.0, 10.0, 10.0, 10.0], 0.1),
    # PI (0.8 + 2/s) around a dc motor speed 2/(0.5 s + 1), 20 ms of transport delay
    ("pi_motor_T0.02", [1.6, 4.0], [0.5, 1.0, 0.0], 0.02),
    ("fin_servo_K100_T1ms", [FIN3_NUM[0] * 100.0], FIN3_DEN, 1e-3),
    ("first_order_T1", [2.0], [1.0, 1.0], 1.0),
]


def exact_delay_margins(num, den, T, w_max):
    L = lambda w: tf_eval(num, den, mp.mpc(0, w)) * mp.exp(mp.mpc(0, -w * T))
    G = lambda w: tf_eval(num, den, mp.mpc(0, w))
    nr, ni = poly_jw(num)
    dr, di = poly_jw(den)
    n2 = padd(pmul(nr, nr), pmul(ni, ni))
    d2 = padd(pmul(dr, dr), pmul(di, di))
    wgc = [mp.findroot(lambda x: abs(G(x)) ** 2 - 1, w)
           for w in real_roots(padd(n2, d2, -1)) if w > 0]
    pm = [(mp.degrees(mp.arg(L(w))) % 360) - 180 for w in wgc]
    dm = [mp.radians(p % 360) / w for p, w in zip(pm, wgc)]
    # phase crossovers: Im L = 0 with Re L < 0 on (0, w_max], from a dense bracket
    ws = np.concatenate([np.linspace(1e-9, w_max, 200001)])
    im = np.array([complex(L(x)).imag for x in ws[::20]])
    wss = ws[::20]
    wpc, gm = [], []
    for k in range(len(wss) - 1):
        if np.sign(im[k]) != np.sign(im[k + 1]):
            w = mp.findroot(lambda x: mp.im(L(x)), (mp.mpf(wss[k]), mp.mpf(wss[k + 1])),
                            solver="anderson")
            v = L(w)
            if v.real < 0:
                wpc.append(float(w))
                gm.append(float(1 / abs(v)))
    # distance to -1: local minima of a dense sampling, polished
    d = lambda x: abs(1 + L(x))
    ds = np.array([float(d(x)) for x in wss])
    cands = [(mp.mpf(ds[0]), mp.mpf(0))]
    for k in range(1, len(wss) - 1):
        if ds[k] <= ds[k - 1] and ds[k] <= ds[k + 1]:
            w = mp.findroot(lambda x: mp.diff(lambda y: d(y) ** 2, x), mp.mpf(wss[k]))
            cands.append((d(w), w))
    sm, wms = min(cands, key=lambda t: t[0])
    return {"wgc": rl([float(w) for w in wgc]), "pm": rl([float(p) for p in pm]),
            "dm": rl([float(x) for x in dm]), "wpc": rl(wpc), "gm": rl(gm),
            "sm": r(float(sm)), "wms": r(float(wms)), "w_max": r(w_max)}


def nyquist_count_dense(num, den, T):
    """Closed-loop RHP poles of 1 + G e^{-sT} = 0 by the argument principle on a very dense
    contour: a quarter circle of radius 1e-6 around an integrator, then the axis to 1e6 rad/s
    (the cases have no other poles on the axis)."""
    eps = 1e-6 if np.polyval(den, 0.0) == 0 else 0.0
    arc = eps * np.exp(1j * np.linspace(0, np.pi / 2, 2001)) if eps else np.array([0j])
    w = np.concatenate([np.linspace(eps, 10, 400001)[1:], np.logspace(1, 6, 400001)[1:]])
    sv = np.concatenate([arc, 1j * w])
    g = np.polyval(num, sv) / np.polyval(den, sv) * np.exp(-sv * T)
    ph = np.unwrap(np.angle(1 + g))
    n = -(ph[-1] - ph[0]) / np.pi
    p = sum(1 for z in np.roots(den) if z.real > 1e-12)
    return int(round(n)) + p


def delayed_data():
    out = []
    for name, num, den, T in DELAY_CASES:
        g = ct.tf(num, den)
        mags = [abs(z) for z in np.concatenate([np.roots(num), np.roots(den)]) if abs(z) > 0]
        lo = math.floor(math.log10(min(mags) if mags else 1.0)) - 2
        hi = math.ceil(math.log10(max(mags) if mags else 1.0)) + 2
        w_max = 10.0 ** (hi - 1)
        omega = np.logspace(lo, hi, 2000)
        frd = ct.frd(g(1j * omega) * np.exp(-1j * omega * T), omega)
        gm, pm, sm, wpc, wgc, wms = ct.stability_margins(frd)
        pade = []
        for n in range(1, 9):
            pn, pd = ct.pade(T, n)
            m = ct.stability_margins(g * ct.tf(pn, pd))
            pade.append({"order": n, "gm": r(m[0]), "pm": r(m[1]), "sm": r(m[2]),
                         "wpc": r(m[3]), "wgc": r(m[4]), "wms": r(m[5])})
        cl_unstable = nyquist_count_dense(num, den, T)
        out.append({"name": name, "num": rl(num), "den": rl(den), "delay": r(T),
                    "exact": exact_delay_margins(num, den, T, w_max),
                    "pc_frd": {"gm": r(gm), "pm": r(pm), "sm": r(sm), "wpc": r(wpc),
                               "wgc": r(wgc), "wms": r(wms), "omega": [r(lo), r(hi), 2000]},
                    "pade": pade, "closed_loop_unstable": cl_unstable})
    return out


# ------------------------------------------------------------------------- Bode
def bode_data():
    out = []
    w = np.concatenate([[0.0], np.logspace(-3, 4, 36), [1.0, 361.2]])
    w = np.unique(w)
    tfs = [
        ("fin_servo_K1", FIN3_NUM, FIN3_DEN),
        ("nonminimum_phase", [-1.0, 1.0], [1.0, 3.0, 2.0]),
        ("light_damping", [1.0], [1.0, 2e-3, 1.0]),
        ("triple_integrator_lag", [1.0], [1.0, 1.0, 0.0, 0.0, 0.0]),
        ("biproper_negative", [-2.0, -1.0, 3.0], [1.0, 4.0, 5.0]),
    ]
    for name, num, den in tfs:
        g = ct.tf(num, den)
        resp = np.array([g(1j * x, warn_infinite=False) for x in w])
        out.append({"name": name, "kind": "tf", "num": rl(num), "den": rl(den), "w": rl(w),
                    "response": [[[c(z) for z in resp]]]})
    sss = [
        ("mimo_sysnorm", SYSNORM_A, SYSNORM_B, SYSNORM_C, [[0.5, 0.0], [0.0, -0.25]]),
        ("dc_motor_4_208", *dc_motor()),
    ]
    for name, a, b, cc, d in sss:
        g = ct.ss(a, b, cc, d)
        wp = w[w > 0] if name == "dc_motor_4_208" else w
        fr = g.frequency_response(wp)
        resp = fr.complex  # (p, m, nw)
        out.append({"name": name, "kind": "ss", "A": [rl(x) for x in a], "B": [rl(x) for x in b],
                    "C": [rl(x) for x in cc], "D": [rl(x) for x in d], "w": rl(wp),
                    "response": [[[c(z) for z in resp[i, j]] for j in range(resp.shape[1])]
                                 for i in range(resp.shape[0])]})
    return out


# the MIMO system of python-control's sysnorm_test.py (generated in MATLAB there)
SYSNORM_A = [[-1.017041847539126, -0.224182952826418, 0.042538079149249],
             [-0.310374015319095, -0.516461581407780, -0.119195790221750],
             [-1.452723568727942, 1.7995860837102088, -1.491935830615152]]
SYSNORM_B = [[0.312858596637428, -0.164879019209038],
             [-0.864879917324456, 0.627707287528727],
             [-0.030051296196269, 1.093265669039484]]
SYSNORM_C = [[1.109273297614398, 0.077359091130425, -1.113500741486764],
             [-0.863652821988714, -1.214117043615409, -0.006849328103348]]


def dc_motor():
    """(4-208) with tests/common/lti.rs MOTOR: states (ia, wm, theta), inputs (ea, TL)."""
    ra, la, ki, kb, jm, bm = 1.0, 1e-3, 0.05, 0.05, 1e-5, 1e-5
    a = [[-ra / la, -kb / la, 0.0], [ki / jm, -bm / jm, 0.0], [0.0, 1.0, 0.0]]
    b = [[1.0 / la, 0.0], [0.0, -1.0 / jm], [0.0, 0.0]]
    cc = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    d = [[0.0, 0.0], [0.0, 0.0]]
    return a, b, cc, d


# ------------------------------------------------------------------------- norms
def exact_siso_peak(num, den):
    """The global maximum of |G(jw)| over 0 <= w <= inf: the real roots of the derivative of
    |N(jw)|^2 / |D(jw)|^2 (60 digits), w = 0 and the limit at infinity."""
    nr, ni = poly_jw(num)
    dr, di = poly_jw(den)
    n2 = padd(pmul(nr, nr), pmul(ni, ni))
    d2 = padd(pmul(dr, dr), pmul(di, di))
    stat = padd(pmul(pder(n2), d2), pmul(n2, pder(d2)), -1)
    g = lambda w: abs(tf_eval(num, den, mp.mpc(0, w)))
    cands = [(g(w), w) for w in real_roots(stat) if w > 0]
    cands.append((g(mp.mpf(0)), mp.mpf(0)))
    v, w = max(cands, key=lambda t: t[0])
    return float(v), float(w)


def norms_data():
    out = []
    tfs = [
        ("resonance_0.05", [1.0], [1.0, 0.1, 1.0]),
        ("resonance_1e-3", [1.0], [1.0, 2e-3, 1.0]),
        ("fin_servo_closed_K100", [FIN3_NUM[0] * 100], [FIN3_DEN[0], FIN3_DEN[1], FIN3_DEN[2],
                                                         FIN3_NUM[0] * 100]),
        ("two_peaks", [1.0, 0.0, 4.0], [1.0, 0.06, 2.0009, 0.06, 1.0]),
    ]
    for name, num, den in tfs:
        g = ct.tf(num, den)
        gp, fp = ct.linfnorm(g, tol=1e-13)
        ev, ew = exact_siso_peak(num, den)
        out.append({"name": name, "kind": "tf", "num": rl(num), "den": rl(den),
                    "pc_linf": [r(gp), r(fp)], "exact_peak": [r(ev), r(ew)],
                    "pc_h2": r(ct.norm(g, 2))})
    d_mimo = [[0.5, 0.0], [0.0, -0.25]]
    cases = [("mimo_sysnorm", SYSNORM_A, SYSNORM_B, SYSNORM_C, [[0.0, 0.0], [0.0, 0.0]]),
             ("mimo_sysnorm_D", SYSNORM_A, SYSNORM_B, SYSNORM_C, d_mimo)]
    for name, a, b, cc, d in cases:
        g = ct.ss(a, b, cc, d)
        gp, fp = ct.linfnorm(g, tol=1e-13)
        # another route: the largest singular value maximised by scipy from a dense grid
        # (and w = 0, where this system's peak is)
        sig = lambda w: np.linalg.svd(g(1j * w), compute_uv=False)[0]
        ws = np.concatenate([[0.0], np.logspace(-3, 3, 20001)])
        vals = [sig(x) for x in ws]
        k = int(np.argmax(vals))
        if k == 0:
            peak = (vals[0], 0.0)
        else:
            res = scipy.optimize.minimize_scalar(lambda x: -sig(x), method="bounded",
                                                 bounds=(ws[k - 1], ws[min(k + 1, len(ws) - 1)]),
                                                 options={"xatol": 1e-14})
            peak = (-res.fun, res.x)
        p = scipy.linalg.solve_continuous_lyapunov(np.array(a), -np.array(b) @ np.array(b).T)
        h2_lyap = math.sqrt(np.trace(np.array(cc) @ p @ np.array(cc).T))
        out.append({"name": name, "kind": "ss", "A": [rl(x) for x in a], "B": [rl(x) for x in b],
                    "C": [rl(x) for x in cc], "D": [rl(x) for x in d],
                    "pc_linf": [r(gp), r(fp)], "scipy_peak": [r(peak[0]), r(peak[1])],
                    "pc_h2": r(ct.norm(g, 2)), "scipy_h2": r(h2_lyap if d == [[0.0, 0.0], [0.0, 0.0]]
                                                            else math.inf)})
    return out


# ------------------------------------------------------------------------- bandwidth
def exact_bandwidth(num, den, db=-3.0):
    g = lambda w: abs(tf_eval(num, den, mp.mpc(0, w)))
    level = g(mp.mpf(0)) * mp.power(10, mp.mpf(db) / 20)
    nr, ni = poly_jw(num)
    dr, di = poly_jw(den)
    n2 = padd(pmul(nr, nr), pmul(ni, ni))
    d2 = padd(pmul(dr, dr), pmul(di, di))
    for w in real_roots(padd(n2, [level ** 2 * x for x in d2], -1)):
        if w > 0:
            w = mp.findroot(lambda x: g(x) - level, w)
            if g(w * (1 + mp.mpf(10) ** -20)) < level:
                return float(w)
    return math.inf


def bandwidth_data():
    out = []
    for name, num, den in [
        ("first_order", [5.0], [1.0, 5.0]),
        ("resonant_0.2", [4.0], [1.0, 0.8, 4.0]),
        ("fin_servo_closed_K1", [FIN2_NUM[0]], [1.0, FIN2_DEN[1], FIN2_NUM[0]]),
        ("fin_servo_closed_K100", [FIN3_NUM[0] * 100], [FIN3_DEN[0], FIN3_DEN[1], FIN3_DEN[2],
                                                         FIN3_NUM[0] * 100]),
        ("notch_dip", [1.0, 0.02, 0.25], [1.0, 1.0, 0.25]),
    ]:
        g = ct.tf(num, den)
        out.append({"name": name, "num": rl(num), "den": rl(den), "pc": r(ct.bandwidth(g)),
                    "exact": r(exact_bandwidth(num, den))})
    return out


# ------------------------------------------------------------------------- Nyquist
def nyquist_data():
    out = []
    cart = [[0.02, 0.0, -0.1, 0.0], [1.0, 1.0, 1.0, 0.25, 0.04]]
    for name, num, den, src in [
        ("cart_pendulum", cart[0], cart[1], "python-control nyquist_test.py (FBS Ex. 14.14)"),
        ("cart_pendulum_x3", [3 * x for x in cart[0]], cart[1], "same, gain 3: unstable"),
        ("origin_pole", [3.0], [1.0, 2.0, 2.0, 1.0, 0.0], "nyquist_test.py"),
        ("indentsys", [3.0, 36.0, 108.0], [1.0, 2.0, 1.0, 0.0], "nyquist_test.py (FBS Fig. 10.10)"),
        ("unstable_open_loop", [2.0, 2.0], [1.0, -1.0, 0.0], None),
        ("double_integrator_lead", [10.0, 10.0], [0.1, 1.0, 0.0, 0.0], None),
        ("axis_poles", [1.0], [1.0, 1.0, 4.0, 4.0], "(s + 1)(s^2 + 4): poles at +-2j"),
        ("fin_servo_K400", [FIN3_NUM[0] * 400.0], FIN3_DEN, "unstable closed loop"),
    ]:
        g = ct.tf(num, den)
        resp = ct.nyquist_response(g)
        p = int(sum(1 for z in g.poles() if z.real > 1e-12))
        z = int(sum(1 for z in ct.feedback(g, 1).poles() if z.real >= 0))
        out.append({"name": name, "source": src, "num": rl(num), "den": rl(den),
                    "pc_count": int(resp.count), "P": p, "Z": z})
    return out


# ------------------------------------------------------------------------- root locus
def exact_breakaway(num, den):
    n = [mp.mpf(x) for x in num]
    d = [mp.mpf(x) for x in den]
    p = padd(pmul(n, pder(d)), pmul(pder(n), d), -1)
    while len(p) > 1 and p[0] == 0:
        p = p[1:]
    out = []
    if len(p) <= 1:
        return out
    for z in mp.polyroots(p, maxsteps=2000, extraprec=2000):
        z = mp.mpc(z)
        k = -mpc_poly(den, z) / mpc_poly(num, z)
        if abs(k.imag) <= mp.mpf(10) ** -30 * abs(k) and k.real >= 0:
            out.append([r(float(z.real)), r(float(z.imag)), r(float(k.real))])
    return sorted(out, key=lambda t: float(t[2]))


def root_locus_data():
    out = []
    for name, num, den, gains in [
        ("fin_servo_reduced", FIN2_NUM, FIN2_DEN, [0.0, 1.0, 7.0, 7.5, 100.0]),
        ("fin_servo", FIN3_NUM, FIN3_DEN, [0.0, 1.0, 7.2, 100.0, 273.0, 300.0]),
        ("three_poles", [1.0], [1.0, 3.0, 2.0, 0.0], [0.0, 0.1, 1.0, 6.0, 10.0]),
        ("zero_pair", [1.0, 2.0], [1.0, 2.0, 2.0, 0.0], [0.0, 0.5, 2.0, 20.0]),
        ("break_in", [1.0, 4.0], [1.0, 3.0, 2.0], [0.0, 0.1, 1.0, 5.0]),
    ]:
        g = ct.tf(num, den)
        loci = ct.root_locus_map(g, gains).loci  # (ngains, npoles)
        mx = exact_margins(list(num), list(den))
        out.append({"name": name, "num": rl(num), "den": rl(den), "gains": rl(gains),
                    "pc_poles": [[c(z) for z in sorted(row, key=lambda z: (z.real, z.imag))]
                                 for row in loci],
                    "breakaway": exact_breakaway(num, den),
                    "crossings": [[g_, w] for g_, w in zip(mx["gm"], mx["wpc"])
                                  if g_ not in ("inf",)]})
    return out


# ------------------------------------------------------------------------- sensitivity
def sensitivity_data():
    out = []
    w = np.logspace(-2, 3, 21)
    for name, pn, pd, cn, cd in [
        ("pi_motor", [2.0], [0.5, 1.0], [0.8, 2.0], [1.0, 0.0]),
        ("fin_servo_lead", FIN3_NUM, FIN3_DEN, [50.0, 500.0], [0.01, 1.0]),
    ]:
        P, C = ct.tf(pn, pd), ct.tf(cn, cd)
        four = {"S": ct.feedback(1, P * C), "T": ct.feedback(P * C, 1),
                "PS": ct.feedback(P, C), "CS": ct.feedback(C, P)}
        out.append({"name": name, "kind": "tf", "P": [rl(pn), rl(pd)], "C": [rl(cn), rl(cd)],
                    "w": rl(w), **{k: [c(v(1j * x)) for x in w] for k, v in four.items()}})
    # MIMO: the sysnorm system with a static 2x2 controller
    P = ct.ss(SYSNORM_A, SYSNORM_B, SYSNORM_C, np.zeros((2, 2)))
    kc = [[0.5, 0.1], [-0.2, 0.8]]
    C = ct.ss([], [], [], kc)
    eye = ct.ss([], [], [], np.eye(2))
    four = {"S": ct.feedback(eye, P * C), "T": ct.feedback(P * C, eye),
            "PS": ct.feedback(P, C), "CS": ct.feedback(C, P)}
    out.append({"name": "mimo_static", "kind": "ss", "A": [rl(x) for x in SYSNORM_A],
                "B": [rl(x) for x in SYSNORM_B], "C": [rl(x) for x in SYSNORM_C],
                "K": [rl(x) for x in kc], "w": rl(w),
                **{k: [[[c(z) for z in v(1j * x).ravel()]] for x in w] for k, v in four.items()}})
    return out


# ------------------------------------------------------------------------- discrete time
# Discrete-time models, analysed on the unit circle z = e^{j w Ts}, 0 <= w <= pi/Ts.
# "pc": python-control 0.10.2 (stability_margins by its z-polynomial method, which keeps only
# 0 <= w Ts < pi; frequency_response; linfnorm (slycot ab13dd); norm(sys, 2); bandwidth;
# nyquist_response; feedback poles).  "exact": 60-digit mpmath directly in theta = w Ts on the
# circle (no bilinear map): sign changes of |L|^2 - 1 and Im L on a dense theta grid, each
# polished by findroot; theta = pi (z = -1) is a phase crossover when L(-1) < 0; minima of
# |1 + L| and peaks of |G| as roots of their theta-derivatives; H2 from the Stein equation
# solved exactly (Kronecker form); breakaway points as roots of N D' - N' D.

def strip(p):
    p = [float(x) for x in np.atleast_1d(np.squeeze(p))]
    while len(p) > 1 and p[0] == 0.0:
        p = p[1:]
    return p


def sampled(num, den, ts, method="zoh"):
    g = ct.sample_system(ct.tf(num, den), ts, method)
    return strip(g.num[0][0]), strip(g.den[0][0])


def zeval(coeffs, z):
    acc = mp.mpc(0)
    for a in coeffs:
        acc = acc * z + mp.mpf(a)
    return acc


def zder(coeffs):
    n = len(coeffs) - 1
    return [coeffs[i] * (n - i) for i in range(n)] or [0.0]


def theta_grid():
    """Dense theta grid on (0, pi): geometric near 0, linear across, both dense."""
    return np.unique(np.concatenate([np.geomspace(1e-7, 1e-2, 20001),
                                     np.linspace(1e-2, np.pi, 200001)]))


def mp_bisect(f, a, b):
    """The root of f in the bracket [a, b] by bisection to 1e-45 relative (60 digits)."""
    fa = f(a)
    for _ in range(400):
        m = (a + b) / 2
        if b - a <= mp.mpf(10) ** -45 * max(1, abs(m)):
            break
        fm = f(m)
        if fm == 0:
            return m
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return (a + b) / 2


def exact_discrete_margins(num, den, ts):
    dn, dd = zder(num), zder(den)
    z_of = lambda th: mp.expjpi(th / mp.pi) if False else mp.exp(mp.mpc(0, th))
    L = lambda th: zeval(num, z_of(th)) / zeval(den, z_of(th))
    th = theta_grid()
    zs = np.exp(1j * th)
    with np.errstate(all="ignore"):
        lv = np.polyval(num, zs) / np.polyval(den, zs)
    f_mag = np.abs(lv) ** 2 - 1
    f_im = lv.imag
    ok = np.isfinite(lv) & (np.abs(lv) < 1e12)

    def brackets(f):
        out = []
        for k in range(len(th) - 1):
            if ok[k] and ok[k + 1] and np.sign(f[k]) != np.sign(f[k + 1]) and f[k] != 0:
                out.append((mp.mpf(th[k]), mp.mpf(th[k + 1])))
        return out

    wgc, pm, dm = [], [], []
    for a, b in brackets(f_mag):
        t = mp_bisect(lambda x: abs(L(x)) ** 2 - 1, a, b)
        p = (mp.degrees(mp.arg(L(t))) % 360) - 180
        wgc.append(t / ts)
        pm.append(p)
        dm.append(mp.radians(p % 360) / (t / ts))
    wpc, gm = [], []
    cands = []
    # a pole at z = 1 to rounding of the sampled coefficients (an integrator): L(1) infinite
    at_one = abs(zeval(den, 1)) <= mp.mpf(1e-13) * sum(abs(mp.mpf(x)) for x in den)
    l1 = None if at_one else zeval(num, 1) / zeval(den, 1)
    if l1 is not None:
        cands.append(mp.mpf(0))
    for a, b in brackets(f_im):
        cands.append(mp_bisect(lambda x: mp.im(L(x)), a, b))
    if zeval(den, -1) != 0:
        cands.append(mp.pi)
    for t in cands:
        v = L(t)
        if mp.re(v) <= 0:
            wpc.append(t / ts)
            gm.append(mp.inf if v == 0 else 1 / abs(v))
    # distance to -1: d/dtheta |1 + L|^2 = 2 Re(conj(1 + L) L'(z) j z)
    def slope(t):
        z = z_of(t)
        nv, dv = zeval(num, z), zeval(den, z)
        lp = (zeval(dn, z) * dv - nv * zeval(dd, z)) / dv ** 2
        return mp.re(mp.conj(1 + nv / dv) * lp * mp.mpc(0, 1) * z)
    dist = np.abs(1 + lv)
    sm_c = []
    if l1 is not None:
        sm_c.append((abs(1 + l1), mp.mpf(0)))
    if zeval(den, -1) != 0:
        sm_c.append((abs(1 + L(mp.pi)), mp.pi))
    for k in range(1, len(th) - 1):
        if ok[k - 1] and ok[k] and ok[k + 1] and dist[k] < dist[k - 1] and dist[k] <= dist[k + 1]:
            t = mp_bisect(slope, mp.mpf(th[k - 1]), mp.mpf(th[k + 1]))
            sm_c.append((abs(1 + L(t)), t))
    sm, tms = min(sm_c, key=lambda x: x[0])
    cl = np.polyadd(den, num)
    return {"wgc": rl([float(w) for w in wgc]), "pm": rl([float(p) for p in pm]),
            "dm": rl([float(x) for x in dm]), "wpc": rl([float(w) for w in wpc]),
            "gm": rl([float(g) for g in gm]), "sm": r(float(sm)), "wms": r(float(tms / ts)),
            "stable": bool(all(abs(z) < 1 for z in np.roots(cl)))}


def exact_discrete_breakaway(num, den):
    """Roots z of N D' - N' D with K = -D/N real and >= 0 (60 digits)."""
    n = [mp.mpf(x) for x in num]
    d = [mp.mpf(x) for x in den]
    p = padd(pmul(n, pder(d)), pmul(pder(n), d), -1)
    while len(p) > 1 and p[0] == 0:
        p = p[1:]
    out = []
    if len(p) > 1:
        for z in mp.polyroots(p, maxsteps=2000, extraprec=2000):
            z = mp.mpc(z)
            k = -zeval(den, z) / zeval(num, z)
            if abs(mp.im(k)) <= mp.mpf(10) ** -30 * abs(k) and mp.re(k) >= 0:
                out.append((float(mp.re(k)), c(complex(z))))
    out.sort()
    return [{"gain": r(k), "z": zz} for k, zz in out]


def discrete_loops():
    cases = []
    fn, fd = sampled([FIN3_NUM[0] * 2.0], FIN3_DEN, 5e-4)
    cases.append(("fin_servo_K2_zoh_0.5ms", fn, fd, 5e-4))
    mn, md = sampled([2.0], [0.5, 1.0], 0.01)
    ln_ = list(np.polymul([0.8, -0.78], mn))
    ld_ = list(np.polymul([1.0, -1.0], md))
    cases.append(("pi_motor_zoh_10ms", strip(ln_), strip(ld_), 0.01))
    pn, pd = sampled([100.0], [1.0, 0.2, 100.0], 0.05)
    # half the pair (|L(1)| = 0.5, not 1: a dc gain of exactly 1 would put a gain
    # "crossover" at the rounding of the coefficients near w = 0)
    cases.append(("half_light_pair_zoh_50ms", [0.5 * x for x in pn], pd, 0.05))
    cases.append(("integrator_0.5_over_z_minus_1", [0.5], [1.0, -1.0], 0.1))
    # 4 (s + 0.5) / (s (s + 1)(s + 2)) sampled by Tustin at 0.1 s (zeros at z = -1 to
    # rounding)
    tn, td = sampled([4.0, 2.0], [1.0, 3.0, 2.0, 0.0], 0.1, "tustin")
    cases.append(("lead_lag_integrator_tustin_0.1", tn, td, 0.1))
    out = []
    for name, num, den, ts in cases:
        sys = ct.tf(num, den, ts)
        gm, pm, sm, wpc, wgc, wms = ct.stability_margins(sys, returnall=True)
        summ = ct.stability_margins(sys)
        nyq = ct.nyquist_response(sys, warn_encirclements=False, warn_nyquist=False)
        p_out = sum(1 for z in np.roots(den) if abs(z) > 1 + 1e-12)
        item = {"name": name, "ts": r(ts), "num": rl(num), "den": rl(den),
                "pc": {"all": {"gm": rl(gm), "pm": rl(pm), "sm": rl(sm), "wpc": rl(wpc),
                               "wgc": rl(wgc), "wms": rl(wms)},
                       "summary": rl(summ),
                       "nyquist_count": int(nyq.count),
                       "open_loop_unstable": p_out,
                       "closed_loop_poles": [c(z) for z in
                                             ct.feedback(sys, 1).poles()]},
                "exact": exact_discrete_margins(num, den, ts),
                "breakaway": exact_discrete_breakaway(num, den)}
        out.append(item)
    return out


def discrete_bode():
    out = []
    for name, num, den, ts in [
            ("light_pair_zoh_50ms",) + sampled([100.0], [1.0, 0.2, 100.0], 0.05) + (0.05,),
            ("integrator_0.5_over_z_minus_1", [0.5], [1.0, -1.0], 0.1),
            ("two_delays_lag", [0.2], [1.0, -0.8, 0.0, 0.0], 0.02)]:
        sys = ct.tf(num, den, ts)
        nyq = np.pi / ts
        w = np.concatenate([np.geomspace(1e-3 * nyq, 0.999 * nyq, 37), [nyq]])
        resp = sys.frequency_response(w)
        ex = [zeval(num, mp.exp(mp.mpc(0, mp.mpf(x) * mp.mpf(ts)))) /
              zeval(den, mp.exp(mp.mpc(0, mp.mpf(x) * mp.mpf(ts)))) for x in w]
        out.append({"name": name, "ts": r(ts), "num": rl(num), "den": rl(den), "w": rl(w),
                    "pc_mag": rl(resp.magnitude), "pc_phase": rl(resp.phase),
                    "exact": [c(complex(v)) for v in ex],
                    "pc_grid": rl(ct.freqplot._default_frequency_range(sys))})
    return out


def mp_stein(a, b):
    """P = A P A^T + B B^T exactly (Kronecker form, 60 digits)."""
    n = a.shape[0]
    A = mp.matrix(a.tolist())
    Q = mp.matrix((b @ b.T).tolist())
    K = mp.eye(n * n)
    for i in range(n):
        for j in range(n):
            for k in range(n):
                for l in range(n):
                    K[i * n + j, k * n + l] -= A[i, k] * A[j, l]
    q = mp.matrix([Q[i, j] for i in range(n) for j in range(n)])
    x = mp.lu_solve(K, q)
    return mp.matrix([[x[i * n + j] for j in range(n)] for i in range(n)])


def exact_discrete_peak(a, b, cc, d, ts):
    A, B, C, D = (mp.matrix(m.tolist()) for m in (a, b, cc, d))
    n = a.shape[0]

    def sig(t):
        z = mp.exp(mp.mpc(0, t))
        g = C * mp.inverse(z * mp.eye(n) - A) * B + D
        return max(mp.svd_c(g, compute_uv=False))
    th = np.linspace(0, np.pi, 4001)
    vals = []
    for t in th:
        z = np.exp(1j * t)
        g = cc @ np.linalg.solve(z * np.eye(n) - a, b) + d
        vals.append(np.linalg.svd(g, compute_uv=False)[0])
    k = int(np.argmax(vals))
    if k == 0 or k == len(th) - 1:
        t = mp.mpf(th[k])
    else:
        t = mp_bisect(lambda x: mp.diff(sig, x), mp.mpf(th[k - 1]), mp.mpf(th[k + 1]))
    return sig(t), t / ts


def discrete_norms():
    out = []
    systems = []
    pn, pd = sampled([100.0], [1.0, 0.2, 100.0], 0.05)
    systems.append(("light_pair_zoh_50ms", ct.ss(ct.tf(pn, pd, 0.05))))
    mn, md = sampled([2.0], [0.5, 1.0], 0.01)
    systems.append(("motor_zoh_10ms", ct.ss(ct.tf(mn, md, 0.01))))
    systems.append(("lead_feedthrough", ct.ss(ct.tf([1.0, -0.5], [1.0, 0.3], 0.2))))
    a = np.array([[0.5, 0.2, 0.0], [-0.3, 0.6, 0.1], [0.0, 0.1, -0.4]])
    b = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    cc = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
    d = np.array([[0.1, 0.0], [0.0, 0.2]])
    systems.append(("mimo_3x2x2", ct.ss(a, b, cc, d, 0.1)))
    for name, sys in systems:
        a, b, cc, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
        ts = float(sys.dt)
        gpeak, fpeak = ct.linfnorm(sys)
        h2 = ct.norm(sys, 2)
        P = mp_stein(a, b)
        C = mp.matrix(cc.tolist())
        Dm = mp.matrix(d.tolist())
        h2x = mp.sqrt(sum((C * P * C.T)[i, i] for i in range(cc.shape[0])) +
                      sum(Dm[i, j] ** 2 for i in range(d.shape[0]) for j in range(d.shape[1])))
        pk, wk = exact_discrete_peak(a, b, cc, d, ts)
        out.append({"name": name, "ts": r(ts), "a": [rl(x) for x in a], "b": [rl(x) for x in b],
                    "c": [rl(x) for x in cc], "d": [rl(x) for x in d],
                    "pc": {"hinf": r(gpeak), "fpeak": r(fpeak), "h2": r(h2)},
                    "exact": {"hinf": r(float(pk)), "fpeak": r(float(wk)), "h2": r(float(h2x))}})
    return out


def discrete_bandwidth():
    out = []
    for name, num, den, ts in [
            ("motor_zoh_10ms",) + sampled([2.0], [0.5, 1.0], 0.01) + (0.01,),
            ("light_pair_zoh_50ms",) + sampled([100.0], [1.0, 0.2, 100.0], 0.05) + (0.05,)]:
        sys = ct.tf(num, den, ts)
        dc = mp.mpf(sum(num)) / mp.mpf(sum(den))
        lvl = abs(dc) * mp.mpf(10) ** (mp.mpf(-3) / 20)
        th = theta_grid()
        zs = np.exp(1j * th)
        g = np.abs(np.polyval(num, zs) / np.polyval(den, zs)) - float(lvl)
        k = int(np.nonzero(g < 0)[0][0])
        f = lambda t: abs(zeval(num, mp.exp(mp.mpc(0, t))) / zeval(den, mp.exp(mp.mpc(0, t)))) - lvl
        t = mp_bisect(f, mp.mpf(th[k - 1]), mp.mpf(th[k]))
        try:
            pc = r(ct.bandwidth(sys))
        except ValueError:
            # python-control 0.10.2 brackets the crossing on its grid, which for a
            # discrete model runs past pi/Ts, where the response repeats: no bracket
            pc = "nan"
        out.append({"name": name, "ts": r(ts), "num": rl(num), "den": rl(den),
                    "pc": pc, "exact": r(float(t / ts))})
    return out


def discrete_data():
    return {"loops": discrete_loops(), "bode": discrete_bode(), "norms": discrete_norms(),
            "bandwidth": discrete_bandwidth()}


def main():
    data = {
        "versions": {"python_control": ct.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__, "slycot": slycot.__version__,
                     "mpmath": mp.__version__},
        "margins": margins_data(),
        "delayed_margins": delayed_data(),
        "bode": bode_data(),
        "norms": norms_data(),
        "bandwidth": bandwidth_data(),
        "nyquist": nyquist_data(),
        "root_locus": root_locus_data(),
        "sensitivity": sensitivity_data(),
        "discrete": discrete_data(),
    }
    with open(OUT, "w") as f:
        json.dump(data, f, indent=1)
    # how far python-control is from the exact values
    for m in data["margins"]:
        pc, ex = m["pc"]["all"], m["exact"]
        for key in ["wgc", "wpc"]:
            a, b = [float(x) for x in pc[key]], [float(x) for x in ex[key]]
            if len(a) == len(b) and a:
                err = max(abs(x - y) / abs(y) if y else abs(x) for x, y in zip(sorted(a), b))
                print(f"{m['name']:24s} {key}: python-control vs exact {err:.1e}")
            elif a or b:
                print(f"{m['name']:24s} {key}: python-control {len(a)}, exact {len(b)}")
    for m in data["delayed_margins"]:
        e, p = m["exact"], m["pc_frd"]
        print(f"{m['name']:24s} FRD pm {p['pm']} vs exact {e['pm']}")
    for m in data["discrete"]["loops"]:
        pc, ex = m["pc"]["all"], m["exact"]
        print(f"{m['name']:32s} pc wpc {pc['wpc']} exact {ex['wpc']}; pc wgc {pc['wgc']} "
              f"exact {ex['wgc']}")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
