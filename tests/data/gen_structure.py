#!/usr/bin/env python3
"""Reference data for dynsys's `structure` module (tests/control/structure_*.rs).

Run from the repository root:  python3 tests/data/gen_structure.py
It rewrites tests/data/structure.json (seeded, deterministic for fixed library versions).

Everything comes from python-control 0.10.2 with slycot (the SLICOT routines python-control
calls when slycot is installed), so the numbers are the ones a python-control user sees:
* lyap / dlyap / Sylvester: control.lyap, control.dlyap (slycot sb03md, sb04md / sb04qd)
* Gramians and their Cholesky factors: control.gram(sys, 'c' | 'o' | 'cf' | 'of') (sb03md, sb03od)
* Riccati equations: control.care, control.dare (sb02md / sg02ad: the Schur method on the
  Hamiltonian matrix or the symplectic pencil), with and without the cross term S
* invariant zeros: StateSpace.zeros() (ab08nd)
* Hankel singular values: control.hsvd (eigenvalues of Wo Wc, python-control's method) and the
  values SLICOT's ab09ad returns (square-root method on Cholesky factors: accurate to the
  small end), and the exact values from 60-digit arithmetic (mpmath: Kronecker-form Lyapunov
  solves and the eigenvalues of Wc Wo), which show that the square-root values are the
  accurate ones; balanced reduction: control.balred(sys, r, 'truncate' | 'matchdc') (ab09ad,
  ab09md for models with unstable poles, ab09nd), frequency responses of the results
* minimal realisations: StateSpace.minreal() (tb01pd) on models with hidden uncontrollable and
  unobservable parts and on interconnections that cancel; TransferFunction.minreal()
  (python-control's root matching) on products with common factors; frequency responses of
  the results at fixed frequencies

Each case stores the inputs and the solution, and the script prints the relative residual of
python-control's own solution, so one sees how good the reference itself is.

Complex numbers are [re, im]; matrices are lists of rows.
"""

import json
import os

import control
import mpmath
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

# ---------------------------------------------------------------------------- Riccati
def cplx(z):
    z = complex(z)
    return [float(z.real), float(z.imag)]


def sorted_c(zs):
    return [cplx(z) for z in sorted(np.asarray(zs, dtype=complex), key=lambda z: (round(z.real, 9), z.imag))]


def care_res(a, b, q, r, s, x):
    s = np.zeros_like(b) if s is None else s
    g = np.linalg.solve(r, b.T @ x + s.T)
    res = a.T @ x + x @ a - (x @ b + s) @ g + q
    return relres(res, np.linalg.norm(q) + 2 * np.linalg.norm(a.T @ x) + np.linalg.norm((x @ b + s) @ g))


def dare_res(a, b, q, r, s, x):
    s = np.zeros_like(b) if s is None else s
    g = np.linalg.solve(b.T @ x @ b + r, b.T @ x @ a + s.T)
    res = a.T @ x @ a - x - (a.T @ x @ b + s) @ g + q
    return relres(res, np.linalg.norm(q) + np.linalg.norm(a.T @ x @ a) + np.linalg.norm(x)
                  + np.linalg.norm((a.T @ x @ b + s) @ g))


def riccati_case(a, b, q, r, s, x, l, g):
    """The case with python-control's X, G and closed-loop poles; `poles` are the eigenvalues
    of A - B G computed by numpy from python-control's gain (slycot's own eigenvalues `L`
    come from the Schur form of the Hamiltonian and are stored as `poles_slycot`: for an
    ill-conditioned pole they are the less accurate of the two)."""
    return {"A": mat(a), "B": mat(b), "Q": mat(q), "R": mat(r), "S": None if s is None else mat(s),
            "X": mat(x), "G": mat(g), "poles": sorted_c(np.linalg.eigvals(a - b @ g)),
            "poles_slycot": sorted_c(l)}


care_cases = []
dare_cases = []
for k, (n, m) in enumerate([(1, 1), (2, 1), (3, 1), (3, 2), (4, 2), (5, 1), (6, 2), (8, 3)]):
    # random A, not necessarily stable (a random matrix has unstable modes half the time)
    a = rng.standard_normal((n, n)) * [1.0, 3.0, 0.5][k % 3]
    b = rng.standard_normal((n, m))
    q = sym_psd(n, rank=max(1, n - k % 2)) + 1e-3 * np.eye(n)
    r = sym_psd(m) + 0.5 * np.eye(m)
    s = None if k % 2 == 0 else 0.1 * rng.standard_normal((n, m))
    x, l, g = control.care(a, b, q, r, s)
    note("care", care_res(a, b, q, r, s, x))
    care_cases.append(riccati_case(a, b, q, r, s, x, l, g))
    ad = a / (1.0 + np.max(np.abs(np.linalg.eigvals(a)))) * [1.5, 0.9, 1.2][k % 3]
    x, l, g = control.dare(ad, b, q, r, s)
    note("dare", dare_res(ad, b, q, r, s, x))
    dare_cases.append(riccati_case(ad, b, q, r, s, x, l, g))
# badly scaled: the maglev ball of the crate's defaults at 10 mm (states y, y', i; input e)
g0, mb, rc, lc, x01 = 9.80665, 0.05, 10.0, 0.5, 0.01
a = np.array([[0.0, 1.0, 0.0], [g0 / x01, 0.0, -2.0 * np.sqrt(g0 / (mb * x01))], [0.0, 0.0, -rc / lc]])
b = np.array([[0.0], [0.0], [1.0 / lc]])
q = np.diag([1e4, 1.0, 1e-2])
r = np.array([[1e-2]])
x, l, g = control.care(a, b, q, r)
note("care", care_res(a, b, q, r, None, x))
care_cases.append(riccati_case(a, b, q, r, None, x, l, g))
# singular A in discrete time (a delay state): the doubling algorithm needs no inverse of A
a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
b = np.array([[0.0], [0.0], [1.0]])
q = np.diag([1.0, 0.0, 0.0])
r = np.array([[1.0]])
x, l, g = control.dare(a, b, q, r)
note("dare", dare_res(a, b, q, r, None, x))
dare_cases.append(riccati_case(a, b, q, r, None, x, l, g))

# ---------------------------------------------------------------------------- zeros
W_GRID = [0.01, 0.1, 0.7, 1.0, 3.0, 10.0, 100.0]


def freq(sys, w=W_GRID):
    """[k][i][j] -> [re, im] of G(j w_k)."""
    out = []
    for wk in w:
        g = np.atleast_2d(sys(1j * wk, squeeze=False))
        out.append([[cplx(g[i, j]) for j in range(g.shape[1])] for i in range(g.shape[0])])
    return out


zeros_cases = []
for k, (n, m, p, with_d) in enumerate([(3, 1, 1, False), (4, 1, 1, True), (4, 2, 2, False),
                                        (5, 2, 2, True), (6, 3, 3, False), (5, 2, 3, False),
                                        (6, 3, 2, False), (7, 2, 2, False), (4, 2, 1, True),
                                        (8, 3, 3, True)]):
    a = stable(n)
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((p, n))
    d = rng.standard_normal((p, m)) if with_d else np.zeros((p, m))
    z = control.ss(a, b, c, d).zeros()
    zeros_cases.append({"sys": ss_json(a, b, c, d), "zeros": sorted_c(z)})
# relative degree 2 with exactly zero Markov parameter, and a D of rank 1 in a 2x2 model
a = np.array([[-1.0, 1.0, 0.0], [0.0, -2.0, 1.0], [0.0, 0.0, -3.0]])
b = np.array([[0.0], [0.0], [1.0]])
c = np.array([[1.0, 0.5, 0.0]])
d = np.zeros((1, 1))
zeros_cases.append({"sys": ss_json(a, b, c, d), "zeros": sorted_c(control.ss(a, b, c, d).zeros())})
a = stable(4)
b = rng.standard_normal((4, 2))
c = rng.standard_normal((2, 4))
d = np.array([[1.0, 2.0], [2.0, 4.0]])
zeros_cases.append({"sys": ss_json(a, b, c, d), "zeros": sorted_c(control.ss(a, b, c, d).zeros())})


# ---------------------------------------------------------------------------- minreal (ss)
def orth(n):
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    return q


def hidden(n_min, n_unc, n_uno, m, p):
    """A minimal (n_min) model plus n_unc uncontrollable and n_uno unobservable stable states,
    hidden by a random orthogonal change of coordinates."""
    n = n_min + n_unc + n_uno
    a = np.zeros((n, n))
    a[:n_min, :n_min] = stable(n_min)
    a[n_min:n_min + n_unc, n_min:n_min + n_unc] = stable(n_unc) if n_unc else 0
    a[n_min + n_unc:, n_min + n_unc:] = stable(n_uno) if n_uno else 0
    # couplings that keep the structure: uncontrollable states may drive the others,
    # unobservable ones may be driven
    a[:n_min, n_min:n_min + n_unc] = rng.standard_normal((n_min, n_unc))
    a[n_min + n_unc:, :n_min] = rng.standard_normal((n_uno, n_min))
    b = np.zeros((n, m))
    b[:n_min] = rng.standard_normal((n_min, m))
    b[n_min + n_unc:] = rng.standard_normal((n_uno, m))
    c = np.zeros((p, n))
    c[:, :n_min + n_unc] = rng.standard_normal((p, n_min + n_unc))
    d = np.zeros((p, m))
    q = orth(n)
    return q.T @ a @ q, q.T @ b, c @ q, d


minreal_ss_cases = []
for (n_min, n_unc, n_uno, m, p) in [(2, 1, 0, 1, 1), (3, 0, 2, 1, 1), (3, 1, 1, 2, 1),
                                    (4, 2, 1, 2, 2), (2, 2, 2, 1, 2)]:
    a, b, c, d = hidden(n_min, n_unc, n_uno, m, p)
    sys = control.ss(a, b, c, d)
    r = sys.minreal()
    minreal_ss_cases.append({"name": f"hidden {n_min}+{n_unc}+{n_uno}", "sys": ss_json(a, b, c, d),
                             "order": int(r.nstates), "freq": freq(r)})
# interconnections that cancel: the unity loop L / (1 + L) written with tf arithmetic, realised
# (realised in controllable canonical form by scipy: slycot's td04ad would already be minimal)
l = control.tf([10.0], [1.0, 2.0, 0.0])
cl = control.tf2ss(l / (1 + l), method="scipy")
r = cl.minreal()
minreal_ss_cases.append({"name": "L / (1 + L), L = 10 / (s (s + 2))",
                         "sys": ss_json(cl.A, cl.B, cl.C, cl.D), "order": int(r.nstates),
                         "freq": freq(r)})
# a MIMO interconnection: two plants sharing a lag at -1/30 in series with its inverse-free
# cancelling controller (the pole of the first block at -1/30 meets a zero at -1/30)
p1 = control.ss(control.tf([[[1.0], [2.0]], [[1.0, 1.0], [3.0]]],
                           [[[30.0, 1.0], [1.0, 1.0]], [[1.0, 3.0, 2.0], [1.0, 4.0]]]))
c1 = control.ss(control.tf([[[30.0, 1.0], [0.0]], [[0.0], [1.0]]],
                           [[[1.0, 5.0], [1.0]], [[1.0], [1.0, 6.0]]]))
ser = control.series(c1, p1)
r = ser.minreal()
minreal_ss_cases.append({"name": "MIMO series with a cancelling pair at -1/30",
                         "sys": ss_json(ser.A, ser.B, ser.C, ser.D), "order": int(r.nstates),
                         "freq": freq(r)})
fb = control.feedback(ser, np.eye(2))
r = fb.minreal()
minreal_ss_cases.append({"name": "MIMO unity feedback of that series",
                         "sys": ss_json(fb.A, fb.B, fb.C, fb.D), "order": int(r.nstates),
                         "freq": freq(r)})

# ---------------------------------------------------------------------------- minreal (tf)
minreal_tf_cases = []
# (common factor, rest of the numerator, rest of the denominator), all highest power first
for common, num_rest, den_rest in [
    ([1.0, 1.0], [1.0, 3.0], [1.0, 6.0, 8.0]),
    (np.polymul([1.0, 0.0], [1.0, 2.0, 5.0]), [2.0], [1.0, 0.0]),
    ([1.0, 0.5], np.polymul([1.0, 0.5], [1.0, -1.0]), np.polymul([1.0, 4.0], [1.0, 1.0, 9.0])),
    ([1.0], [1.0, 7.0], [1.0, 3.0, 2.0]),  # nothing cancels
]:
    num = np.polymul(common, num_rest)
    den = np.polymul(common, den_rest)
    g = control.tf(num, den)
    r = g.minreal()
    exact = control.tf(num_rest, den_rest)
    minreal_tf_cases.append({"num": [float(v) for v in num], "den": [float(v) for v in den],
                             "reduced_num": [float(v) for v in r.num[0][0]],
                             "reduced_den": [float(v) for v in r.den[0][0]],
                             "exact_num": [float(v) for v in num_rest],
                             "exact_den": [float(v) for v in den_rest],
                             "freq": freq(r), "freq_exact": freq(exact)})
l = control.tf([10.0], [1.0, 2.0, 0.0])
cl = l / (1 + l)
r = cl.minreal()
exact = control.tf([10.0], [1.0, 2.0, 10.0])
minreal_tf_cases.append({"num": [float(v) for v in cl.num[0][0]], "den": [float(v) for v in cl.den[0][0]],
                         "reduced_num": [float(v) for v in r.num[0][0]],
                         "reduced_den": [float(v) for v in r.den[0][0]],
                         "exact_num": [10.0], "exact_den": [1.0, 2.0, 10.0],
                         "freq": freq(r), "freq_exact": freq(exact)})

# ---------------------------------------------------------------------------- balanced
def hsv_exact(a, b, c, digits=60):
    """Hankel singular values in `digits`-digit arithmetic: Gramians from the Kronecker form
    (I ⊗ A + A ⊗ I) vec X = −vec Q solved by LU, then √eig(Wc Wo)."""
    with mpmath.workdps(digits):
        n = a.shape[0]
        am = mpmath.matrix(a.tolist())

        def lyap_mp(m, q):
            k = mpmath.zeros(n * n, n * n)
            rhs = mpmath.matrix(n * n, 1)
            for i in range(n):
                for j in range(n):
                    rhs[i * n + j] = -q[i, j]
                    for l in range(n):
                        k[i * n + j, l * n + j] += m[i, l]
                        k[i * n + j, i * n + l] += m[j, l]
            x = mpmath.lu_solve(k, rhs)
            return mpmath.matrix([[x[i * n + j] for j in range(n)] for i in range(n)])

        bm, cm = mpmath.matrix(b.tolist()), mpmath.matrix(c.tolist())
        wc = lyap_mp(am, bm * bm.T)
        wo = lyap_mp(am.T, cm.T * cm)
        m = wc * wo
        if n == 1:
            return [float(mpmath.sqrt(m[0, 0]))]
        ev = mpmath.eig(m, left=False, right=False)
        return sorted([float(mpmath.sqrt(mpmath.re(e))) for e in ev], reverse=True)


hsvd_cases = []
for k, (n, m, p) in enumerate([(1, 1, 1), (2, 1, 1), (3, 1, 1), (4, 2, 1), (5, 1, 2), (6, 2, 2),
                               (8, 1, 1), (10, 2, 2)]):
    a = stable(n, scale=[1.0, 4.0, 0.3][k % 3])
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((p, n))
    d = np.zeros((p, m))
    sys = control.ss(a, b, c, d)
    _, _, _, _, hsv_slicot = slycot.ab09ad("C", "B", "N", n, m, p, a, b, c, nr=n, tol=0.0)
    # python-control takes square roots of the eigenvalues of Wo Wc: a tiny value can come out
    # as the root of a negative rounding error, NaN (stored as null)
    hsv_pc = [None if np.isnan(v) else float(np.real(v)) for v in control.hsvd(sys)]
    hsvd_cases.append({"sys": ss_json(a, b, c, d), "hsv_python_control": hsv_pc,
                       "hsv_slicot": [float(v) for v in hsv_slicot], "hsv_exact": hsv_exact(a, b, c)})

balred_cases = []
for k, (n, m, p, order, method, n_unstable) in enumerate([
        (6, 1, 1, 3, "truncate", 0), (6, 1, 1, 3, "matchdc", 0), (8, 2, 2, 4, "truncate", 0),
        (8, 2, 2, 5, "matchdc", 0), (10, 1, 1, 2, "truncate", 0), (7, 1, 2, 4, "truncate", 2),
        (7, 2, 1, 4, "matchdc", 1)]):
    a = stable(n)
    if n_unstable:
        # move n_unstable real eigenvalues to the right half plane: A = V diag V⁻¹ with
        # chosen real eigenvalues
        ev = -np.sort(rng.uniform(0.2, 5.0, n))
        ev[:n_unstable] = rng.uniform(0.3, 2.0, n_unstable)
        v = rng.standard_normal((n, n))
        a = v @ np.diag(ev) @ np.linalg.inv(v)
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((p, n))
    d = rng.standard_normal((p, m)) if k % 2 else np.zeros((p, m))
    sys = control.ss(a, b, c, d)
    red = control.balred(sys, order, method=method)
    balred_cases.append({"sys": ss_json(a, b, c, d), "order": order, "method": method,
                         "n_unstable": n_unstable, "reduced_order": int(red.nstates),
                         "freq": freq(red)})

out = {
    "versions": {"python-control": control.__version__, "slycot": slycot.__version__,
                 "scipy": scipy.__version__, "numpy": np.__version__},
    "seed": SEED,
    "lyap": lyap_cases,
    "dlyap": dlyap_cases,
    "sylvester": sylvester_cases,
    "gram": gram_cases,
    "care": care_cases,
    "dare": dare_cases,
    "w": W_GRID,
    "zeros": zeros_cases,
    "minreal_ss": minreal_ss_cases,
    "minreal_tf": minreal_tf_cases,
    "hsvd": hsvd_cases,
    "balred": balred_cases,
}
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "structure.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1, allow_nan=False)
    f.write("\n")
for kind, value in sorted(worst.items()):
    print(f"python-control's worst relative residual / factor error, {kind}: {value:.2e}")
print(f"wrote {path}")
