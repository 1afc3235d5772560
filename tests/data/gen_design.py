#!/usr/bin/env python3
"""Reference data for dynsys's `design` module (tests/control/design_*.rs).

Run from the repository root:  python3 tests/data/gen_design.py
It rewrites tests/data/design.json (seeded, deterministic for fixed library versions).

Everything comes from python-control 0.10.2 with slycot:
* place (scipy's place_poles, method "YT") and acker (Ackermann's formula) for single-input
  models, where the gain is unique; place for multi-input models, where only the closed-loop
  poles are determined (the gain is stored for information)
* lqr, dlqr (slycot sb02md / sg02ad through care / dare), with and without the cross weight N
* lqe, dlqe: python-control's lqe(A, G, C, QN, RN) is care(A', C', G QN G', RN) with L the
  transposed gain (dlqe: dare, the predictor gain A P C' (C P C' + RN)^-1); it rejects G QN G'
  when rounding makes it asymmetric by an ulp, so the script calls care / dare itself on the
  symmetrised G QN G', which is what lqe computes
* the chapter's models at their equilibria: the inverted pendulum (theta = pi) and the maglev
  ball at 10 mm, with the crate's default parameters

The closed-loop poles `E` are numpy's eigenvalues of A - B K (A - L C) from python-control's
gain; python-control's own E is stored as `E_python_control`: in 0.10.2 it is accurate to
single precision only for some cases (the inverted pendulum's LQR poles: -3.2472546100616455
against -3.2472546281...).

Complex numbers are [re, im]; matrices are lists of rows.
"""

import json
import os

import control
import numpy as np
import scipy
import slycot

SEED = 20261415
rng = np.random.default_rng(SEED)


def mat(m):
    return [[float(v) for v in row] for row in np.atleast_2d(m)]


def cplx(z):
    z = complex(z)
    return [float(z.real), float(z.imag)]


def sorted_c(zs):
    return [cplx(z) for z in sorted(np.asarray(zs, dtype=complex), key=lambda z: (round(z.real, 9), z.imag))]


def sym_psd(n, rank=None):
    rank = n if rank is None else rank
    g = rng.standard_normal((n, rank))
    return g @ g.T


def random_poles(n):
    """n stable poles: real ones and conjugate pairs, distinct."""
    poles = []
    while len(poles) < n:
        if n - len(poles) >= 2 and rng.uniform() < 0.4:
            re, im = -rng.uniform(0.5, 4.0), rng.uniform(0.3, 3.0)
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(complex(-rng.uniform(0.5, 6.0), 0.0))
    return np.array(poles)


# the chapter's models at their equilibria (crate defaults)
G0 = 9.80665
pend_a = np.array([[0.0, 1.0], [G0 / 1.0, 0.0]])  # m = 1 kg, l = 1 m, b = 0, theta = pi
pend_b = np.array([[0.0], [1.0]])
mb, rc, lc, x01 = 0.05, 10.0, 0.5, 0.01
mag_a = np.array([[0.0, 1.0, 0.0], [G0 / x01, 0.0, -2.0 * np.sqrt(G0 / (mb * x01))], [0.0, 0.0, -rc / lc]])
mag_b = np.array([[0.0], [0.0], [1.0 / lc]])

# ---------------------------------------------------------------------------- SISO place / acker
siso_cases = []
for name, a, b, poles in [
    ("inverted pendulum", pend_a, pend_b, np.array([-3.0 + 2.0j, -3.0 - 2.0j])),
    ("maglev ball at 10 mm", mag_a, mag_b, np.array([-20.0 + 15.0j, -20.0 - 15.0j, -60.0])),
]:
    siso_cases.append({"name": name, "A": mat(a), "B": mat(b), "poles": sorted_c(poles),
                       "K_place": mat(control.place(a, b, poles)),
                       "K_acker": mat(control.acker(a, b, poles))})
for k, n in enumerate([1, 2, 3, 4, 5, 6]):
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, 1))
    poles = random_poles(n)
    siso_cases.append({"name": f"random n = {n}", "A": mat(a), "B": mat(b), "poles": sorted_c(poles),
                       "K_place": mat(control.place(a, b, poles)),
                       "K_acker": mat(control.acker(a, b, poles))})

# ---------------------------------------------------------------------------- MIMO place
mimo_cases = []
for k, (n, m) in enumerate([(3, 2), (4, 2), (5, 2), (5, 3), (6, 2), (6, 3), (8, 3), (4, 4)]):
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, m))
    poles = random_poles(n)
    if k == 2:
        # a repeated pole (allowed up to rank B times)
        poles = np.array([-1.0, -1.0, -2.0, -3.0 + 1.0j, -3.0 - 1.0j])
    kk = control.place(a, b, poles)
    mimo_cases.append({"A": mat(a), "B": mat(b), "poles": sorted_c(poles), "K_python_control": mat(kk),
                       "closed_loop_poles_python_control": sorted_c(np.linalg.eigvals(a - b @ kk))})

# ---------------------------------------------------------------------------- LQR
lqr_cases = []
for name, a, b, q, r in [
    ("inverted pendulum", pend_a, pend_b, np.diag([10.0, 1.0]), np.array([[1.0]])),
    ("maglev ball at 10 mm", mag_a, mag_b, np.diag([1e4, 1.0, 1e-2]), np.array([[1e-2]])),
]:
    kk, s, e = control.lqr(a, b, q, r)
    lqr_cases.append({"name": name, "A": mat(a), "B": mat(b), "Q": mat(q), "R": mat(r), "N": None,
                      "K": mat(kk), "S": mat(s), "E": sorted_c(np.linalg.eigvals(a - b @ kk)),
                      "E_python_control": sorted_c(e)})
for k, (n, m) in enumerate([(2, 1), (3, 1), (4, 2), (5, 2), (6, 3)]):
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, m))
    q = sym_psd(n) + 0.1 * np.eye(n)
    r = sym_psd(m) + 0.5 * np.eye(m)
    nn = None
    if k % 2 == 1:
        # a cross weight small enough that Q - N R^-1 N' stays positive definite
        nn = 0.05 * rng.standard_normal((n, m))
        kk, s, e = control.lqr(a, b, q, r, nn)
    else:
        kk, s, e = control.lqr(a, b, q, r)
    lqr_cases.append({"name": f"random {n}x{m}", "A": mat(a), "B": mat(b), "Q": mat(q), "R": mat(r),
                      "N": None if nn is None else mat(nn), "K": mat(kk), "S": mat(s),
                      "E": sorted_c(np.linalg.eigvals(a - b @ kk)), "E_python_control": sorted_c(e)})

dlqr_cases = []
for k, (n, m) in enumerate([(2, 1), (3, 1), (4, 2), (5, 2), (6, 3)]):
    a = rng.standard_normal((n, n))
    a = a * 1.3 / np.max(np.abs(np.linalg.eigvals(a)))  # some modes outside the unit circle
    b = rng.standard_normal((n, m))
    q = sym_psd(n) + 0.1 * np.eye(n)
    r = sym_psd(m) + 0.5 * np.eye(m)
    nn = None
    if k % 2 == 1:
        nn = 0.05 * rng.standard_normal((n, m))
        kk, s, e = control.dlqr(a, b, q, r, nn)
    else:
        kk, s, e = control.dlqr(a, b, q, r)
    dlqr_cases.append({"A": mat(a), "B": mat(b), "Q": mat(q), "R": mat(r),
                       "N": None if nn is None else mat(nn), "K": mat(kk), "S": mat(s),
                       "E": sorted_c(np.linalg.eigvals(a - b @ kk)), "E_python_control": sorted_c(e)})

# ---------------------------------------------------------------------------- LQE
lqe_cases = []
dlqe_cases = []
for k, (n, g_cols, p) in enumerate([(2, 1, 1), (3, 2, 1), (4, 2, 2), (5, 1, 2), (6, 3, 3)]):
    a = rng.standard_normal((n, n))
    g = rng.standard_normal((n, g_cols))
    c = rng.standard_normal((p, n))
    qn = sym_psd(g_cols) + 0.1 * np.eye(g_cols)
    rn = sym_psd(p) + 0.2 * np.eye(p)
    w = g @ qn @ g.T
    w = (w + w.T) / 2
    pp, e, lt = control.care(a.T, c.T, w, rn)
    l = lt.T
    lqe_cases.append({"A": mat(a), "G": mat(g), "C": mat(c), "QN": mat(qn), "RN": mat(rn),
                      "L": mat(l), "P": mat(pp), "E": sorted_c(np.linalg.eigvals(a - l @ c)),
                      "E_python_control": sorted_c(e)})
    ad = a * 1.2 / np.max(np.abs(np.linalg.eigvals(a)))
    pp, e, lt = control.dare(ad.T, c.T, w, rn)
    l = lt.T
    dlqe_cases.append({"A": mat(ad), "G": mat(g), "C": mat(c), "QN": mat(qn), "RN": mat(rn),
                       "L": mat(l), "P": mat(pp), "E": sorted_c(np.linalg.eigvals(ad - l @ c)),
                       "E_python_control": sorted_c(e)})

out = {
    "versions": {"python-control": control.__version__, "slycot": slycot.__version__,
                 "scipy": scipy.__version__, "numpy": np.__version__},
    "seed": SEED,
    "siso_place": siso_cases,
    "mimo_place": mimo_cases,
    "lqr": lqr_cases,
    "dlqr": dlqr_cases,
    "lqe": lqe_cases,
    "dlqe": dlqe_cases,
}
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "design.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1, allow_nan=False)
    f.write("\n")
print(f"wrote {path}")
