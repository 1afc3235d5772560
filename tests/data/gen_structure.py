#!/usr/bin/env python3
"""Reference data for dynsys's `structure` module (tests/control/structure_*.rs).

Run from the repository root:  python3 tests/data/gen_structure.py
It rewrites tests/data/structure.json (seeded, deterministic for fixed library versions).

Everything comes from python-control 0.10.2 with slycot (the SLICOT routines python-control
calls when slycot is installed), so the numbers are the ones a python-control user sees:
* lyap / dlyap / Sylvester: control.lyap, control.dlyap (slycot sb03md, sb04md / sb04qd)
* Gramians and their Cholesky factors: control.gram(sys, 'c' | 'o' | 'cf' | 'of') (sb03md, sb03od)

Each case stores the inputs and the solution, and the script prints the relative residual of
python-control's own solution, so one sees how good the reference itself is.

Complex numbers are [re, im]; matrices are lists of rows.
"""

import json
import os

import control
import numpy as np
import scipy
import slycot

SEED = 20261414
rng = np.random.default_rng(SEED)


def mat(m):
    return [[float(v) for v in row] for row in np.atleast_2d(m)]


def ss_json(a, b, c, d):
    return {"A": mat(a), "B": mat(b), "C": mat(c), "D": mat(d)}


def stable(n, margin=None, scale=1.0):
    """Random stable A (ControlSystems' ssrand: shift by the rightmost real part + margin)."""
    a = rng.standard_normal((n, n))
    if margin is None:
        margin = rng.uniform(0.1, 1.0)
    a = a - (np.max(np.linalg.eigvals(a).real) + margin) * np.eye(n)
    return scale * a


def schur_stable(n):
    """Random A with spectral radius < 1 (discrete-time stable)."""
    a = rng.standard_normal((n, n))
    rho = np.max(np.abs(np.linalg.eigvals(a)))
    return a * rng.uniform(0.3, 0.95) / rho


def sym_psd(n, rank=None):
    rank = n if rank is None else rank
    g = rng.standard_normal((n, rank))
    return g @ g.T


def sym_indef(n):
    g = rng.standard_normal((n, n))
    return g + g.T


def relres(res, scale):
    return float(np.linalg.norm(res) / scale)


worst = {}


def note(kind, value):
    worst[kind] = max(worst.get(kind, 0.0), value)


# ---------------------------------------------------------------------------- Lyapunov
lyap_cases = []
for k, n in enumerate([1, 2, 3, 4, 5, 6, 8, 10, 3, 5]):
    a = stable(n, scale=[1.0, 10.0, 0.1, 1.0, 3.0][k % 5])
    q = sym_psd(n) if k % 3 != 2 else sym_indef(n)
    x = control.lyap(a, q)
    note("lyap", relres(a @ x + x @ a.T + q, np.linalg.norm(a) * np.linalg.norm(x) + np.linalg.norm(q)))
    lyap_cases.append({"A": mat(a), "Q": mat(q), "X": mat(x)})
# a non-normal case: large off-diagonal coupling
a = np.array([[-1.0, 100.0, 0.0], [0.0, -2.0, 100.0], [0.0, 0.0, -3.0]])
q = np.eye(3)
lyap_cases.append({"A": mat(a), "Q": mat(q), "X": mat(control.lyap(a, q))})

dlyap_cases = []
for k, n in enumerate([1, 2, 3, 4, 5, 6, 8, 10]):
    a = schur_stable(n)
    q = sym_psd(n) if k % 3 != 2 else sym_indef(n)
    x = control.dlyap(a, q)
    note("dlyap", relres(a @ x @ a.T - x + q, np.linalg.norm(a) ** 2 * np.linalg.norm(x) + np.linalg.norm(q)))
    dlyap_cases.append({"A": mat(a), "Q": mat(q), "X": mat(x)})

sylvester_cases = []
for n, m in [(1, 1), (2, 3), (3, 2), (4, 4), (5, 2), (6, 3)]:
    a = stable(n)
    b = stable(m)
    c = rng.standard_normal((n, m))
    x = control.lyap(a, b, c)  # A X + X B + C = 0
    note("sylvester", relres(a @ x + x @ b + c, (np.linalg.norm(a) + np.linalg.norm(b)) * np.linalg.norm(x)))
    sylvester_cases.append({"A": mat(a), "B": mat(b), "C": mat(c), "X": mat(x)})

# ---------------------------------------------------------------------------- Gramians
gram_cases = []
for k, (n, m, p) in enumerate([(1, 1, 1), (2, 1, 1), (3, 1, 2), (4, 2, 1), (5, 2, 2), (6, 1, 1),
                               (8, 3, 2), (10, 2, 3)]):
    a = stable(n, scale=[1.0, 5.0, 0.2][k % 3])
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((p, n))
    d = np.zeros((p, m))
    sys = control.ss(a, b, c, d)
    wc = control.gram(sys, "c")
    wo = control.gram(sys, "o")
    rc = control.gram(sys, "cf")
    ro = control.gram(sys, "of")
    note("gram", relres(rc.T @ rc - wc, np.linalg.norm(wc)))
    note("gram", relres(ro.T @ ro - wo, np.linalg.norm(wo)))
    gram_cases.append({"sys": ss_json(a, b, c, d), "Wc": mat(wc), "Wo": mat(wo), "Rc": mat(rc),
                       "Ro": mat(ro)})

out = {
    "versions": {"python-control": control.__version__, "slycot": slycot.__version__,
                 "scipy": scipy.__version__, "numpy": np.__version__},
    "seed": SEED,
    "lyap": lyap_cases,
    "dlyap": dlyap_cases,
    "sylvester": sylvester_cases,
    "gram": gram_cases,
}
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "structure.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
for kind, value in sorted(worst.items()):
    print(f"python-control's worst relative residual / factor error, {kind}: {value:.2e}")
print(f"wrote {path}")
