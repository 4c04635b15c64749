#!/usr/bin/env python3
# Over 600 lines on purpose: the scipy peer of the benchmark is one self-contained script
# (both models, their onsets and starts, as a user would write them) so that it can be read
# and run alone, beside the program it is compared with.
"""scipy.integrate.solve_bvp peers of the two model sweeps of
`crates/theory/examples/sweeps.rs`, on the SAME formulation as shellindent-theory.

    python3 bench/sweeps_scipy.py [--tol TOL] [--repeat R] [--out FILE] [--only axisym|tension_field]
    python3 bench/sweeps_scipy.py [--tol TOL] --reference

Prints one JSON line per model, `{"model", "points", "median_s", "repeats", "failed"}`,
and with `--out` writes the forces of the last run,
`{"axisym": [[Δ, F], ...], "tension_field": [[Δ, F, L_I, L_O, C], ...]}` (`[Δ, null]`
where a depth failed), the same layout as the Rust example.

What is transcribed from the Rust sources (the specification):

* `point_load_core.rs`: the core in t = ρ^{2/3}, unknowns y = (Z, ω, σ), regular part f
  (`core_rhs`, vectorized over the mesh) and singular term S = [[0,0,0],[0,0,1],[0,0,-5]],
  passed to solve_bvp as `S=` (the point t = 0 is a mesh node; f is finite there).
* `membrane.rs`: BCs Z(0) = -Δ, σ(0) = 0 and the two far-field conditions at
  ρ_∞ = 2√Δ + 24; F is solve_bvp's parameter p[0]; the cold guess (60 nodes, t_∞ (i/59)²)
  and the warm guess (previous solution's coarsened mesh, extended to the new t_∞, values
  from its interpolant, Z and F scaled by Δ/Δ_prev); `solve_depth`: warm guess first, else
  a cold start at min(0.5, Δ) and a march in Δ with max factor 1.5.
* `tension_field.rs` + `multipoint.rs`: the core on t ∈ [0, L_I^{2/3}] and the outer region
  ρ ∈ [L_O, ρ_∞] stacked on s ∈ [0, 1] (dy_r/ds = L_r f_r(x_r(s))), y = (Z, ω, σ, Z, Ψ, Ψ'),
  p = (F, C, L_I, L_O), the 10 BCs with the closed-form annulus primitives, ρ_∞ fixed per
  solve at (predicted L_O) + 30, the guess from the axisymmetric solution at the start depth
  and the continuation predictor `continue_from`; `solve_depth`: march from the previous
  solution with max factor 1.3, else from the axisymmetric solution near the onset.
* `continuation.rs`: `march` (geometric steps, ×1.2 in ln q after a success up to the max
  factor, halved in ln q after a failure, give up below q = 1.001).
* `solver.rs`: `coarsened_mesh` (pairs of intervals merged while 8·max(rms residual) < tol/20),
  from solve_bvp's `rms_residuals`.

Δ_c (only used to decide that a depth is above the onset, and to pick the start depth
min(Δ, Δ_c + 0.1)) is the independent reference value of bench/REFERENCE.md,
2.51960731518, instead of being recomputed by a Brent search as the Rust side does once per
process (the Rust side caches it, so it is outside its median for repeats ≥ 3).
"""
import argparse
import json
import math
import statistics
import sys
import time
import warnings

import numpy as np
from scipy.integrate import solve_bvp

PI = math.pi
TOL = 1e-6
MAX_NODES = 100_000  # shellindent-bvp Options::default().max_nodes
DELTA_C = 2.51960731518  # bench/REFERENCE.md (B)
SING = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -5.0]])


class Failed(Exception):
    pass


# ---------------------------------------------------------------- point-load core
def core_coefficient(force):
    return np.cbrt(9.0 * force * force / (64.0 * PI * PI))


def _parts(t, om, sg, force):
    a = core_coefficient(force)
    t3 = t * t * t
    chi = 1.0 / (1.0 + t3 * t3)
    w = chi * a + t * t * om
    g = force / PI - t3
    n = 3.0 * g * g / (32.0 * w * w)
    p = (om * (6.0 * chi * a * t * om + 4.0 * t3 * om * om - 2.0 * a * a * chi * chi * t3 * t * t)
         + 2.0 * a * a * chi * chi * t3 * (w + a)
         + chi * (9.0 * t3 / 32.0 - 9.0 * force / (16.0 * PI))) / (w * w)
    q_hat = sg + 2.0 * om + t * p
    return a, chi, w, g, n, p, q_hat


def core_rhs(t, y, force):
    """Regular part f(t, y) of the core, y = (Z, ω, σ) of shape (3, m)."""
    om, sg = y[1], y[2]
    a, chi, w, g, n, p, q_hat = _parts(t, om, sg, force)
    t3 = t * t * t
    k = t * (2.0 * t * p - 12.0 * om) / (3.0 * w)
    r = t3 * chi * n * (6.0 * chi - 1.0) + 0.375 * t + 9.0 * chi * g / (16.0 * w * w)
    c6 = 6.0 * t3 * chi * chi * a
    return np.array([
        1.5 * t * t + 0.75 * g / w,
        p + c6,
        -4.0 * p + 3.0 * k * q_hat + 3.0 * r - 8.0 * c6,
    ])


def physical_w(t, y, force):
    a = core_coefficient(force)
    chi = 1.0 / (1.0 + t ** 6)
    return chi * a + t * t * y[1]


def physical(t, y, force):
    a, chi, w, g, n, p, q_hat = _parts(t, y[1], y[2], force)
    return y[0], w, chi * n + t * t * (y[2] + 8.0 * y[1]) / 3.0


def hoop_times_t(t, y, force):
    a, chi, w, g, n, p, q_hat = _parts(t, y[1], y[2], force)
    return (2.0 * t * t * q_hat + w) / 3.0


def unknowns(t, z, w, u, force):
    chi = 1.0 / (1.0 + t ** 6)
    g = force / PI - t ** 3
    n = 3.0 * g * g / (32.0 * w * w)
    om = (w - chi * core_coefficient(force)) / (t * t)
    eps = (u - chi * n) / (t * t)
    return np.array([z, om, 3.0 * eps - 8.0 * om])


def far_field(rho, z, psi, dpsi, force):
    psi0 = 0.5 * rho - force / (2.0 * PI * rho)
    dpsi0 = 0.5 + force / (2.0 * PI * rho * rho)
    pt = psi - psi0
    dpt = dpsi - dpsi0
    q = 2.0 * rho * rho / (rho * rho - force / PI)
    kappa = math.sqrt(abs(q)) + 0.5 / rho
    return [z - (dpt + pt / rho), dpt + kappa * pt]


# ---------------------------------------------------------------- solver helpers
def solve(fun, bc, x, y, p, S):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with np.errstate(all="ignore"):
            try:
                sol = solve_bvp(fun, bc, x, y, p=p, S=S, tol=TOL, bc_tol=TOL,
                                max_nodes=MAX_NODES)
            except (ValueError, ZeroDivisionError, np.linalg.LinAlgError) as e:
                # Non-finite iterates (the Rust solver reports these as a failed solve).
                raise Failed(f"solve_bvp raised {e!r}") from e
    if sol.status != 0 or not np.all(np.isfinite(sol.p)) or not np.all(np.isfinite(sol.y)):
        raise Failed(f"solve_bvp status {sol.status}: {sol.message}")
    return sol


def coarsened_mesh(sol, tol=None):
    """shellindent-bvp's `Solution::coarsened_mesh` on solve_bvp's rms_residuals."""
    tol = TOL if tol is None else tol
    x = list(sol.x)
    r = list(sol.rms_residuals)
    while True:
        nx, nr = [x[0]], []
        i, merged = 0, False
        while i < len(r):
            if i + 1 < len(r) and 8.0 * max(r[i], r[i + 1]) < tol / 20.0:
                nr.append(8.0 * max(r[i], r[i + 1]))
                nx.append(x[i + 2])
                i += 2
                merged = True
            else:
                nr.append(r[i])
                nx.append(x[i + 1])
                i += 1
        x, r = nx, nr
        if not merged or len(x) < 8:
            return np.array(x)


def extend_mesh(x, end):
    out = [t for t in x if t < end * (1.0 - 1e-12)]
    last = out[-1] if out else 0.0
    if len(x) >= 2:
        h = max(x[-1] - x[-2], (end - last) * 1e-3)
    else:
        h = end - last
    t = last
    while t + h < end - 0.5 * h:
        t += h
        out.append(t)
        h *= 1.1
    out.append(end)
    return np.array(out)


def march(start, target, max_factor, depth, step):
    """crates/theory/src/continuation.rs `march`."""
    cur = start
    factor = max_factor
    while True:
        d0 = depth(cur)
        if abs(d0 - target) <= 1e-12 * abs(target):
            return cur
        nxt = min(d0 * factor, target) if target > d0 else max(d0 / factor, target)
        try:
            cur = step(cur, nxt)
            factor = min(math.exp(math.log(factor) * 1.2), max_factor)
        except Failed:
            factor = math.sqrt(factor)
            if factor < 1.001:
                raise


def golden_minimum(f, a, b):
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(200):
        if abs(b - a) < 1e-13 * (1.0 + abs(a)):
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    x = 0.5 * (a + b)
    return x, f(x)


# ---------------------------------------------------------------- membrane model
class Membrane:
    """A solved axisymmetric membrane shell (MembraneSolution)."""

    def __init__(self, delta, force, rho_inf, sol):
        self.delta, self.force, self.rho_inf, self.sol = delta, force, rho_inf, sol

    def state(self, rho):
        """(Z, Z', Ψ, σ_rr, σ_θθ) at ρ > 0 (scalar)."""
        t = rho ** (2.0 / 3.0)
        y = self.sol.sol(np.array([t]))
        f = core_rhs(np.array([t]), y, self.force)[:, 0]
        w = physical_w(t, y[:, 0], self.force)
        return (y[0, 0], f[0] / (1.5 * math.sqrt(t)), math.sqrt(t) * w, w / t,
                hoop_times_t(t, y[:, 0], self.force) / t)

    def hoop(self, rho):
        return self.state(rho)[4]

    def hoop_minimum(self):
        x = self.sol.x
        h = hoop_times_t(x[1:], self.sol.y[:, 1:], self.force) / x[1:]
        i = int(np.argmin(h)) + 1
        lo = max(x[i - 1], x[1] * 1e-3)
        hi = x[min(i + 1, len(x) - 1)]

        def ht(t):
            y = self.sol.sol(np.array([t]))[:, 0]
            return hoop_times_t(t, y, self.force) / t

        tmin, smin = golden_minimum(ht, lo, hi)
        return smin, tmin ** 1.5

    def compressive_zone(self):
        hmin, rmin = self.hoop_minimum()
        if hmin >= 0.0:
            return None
        h = self.hoop
        lo = rmin
        while h(lo) < 0.0:
            lo *= 0.5
        hi = rmin
        while h(hi) < 0.0:
            hi = hi * 1.5 + 0.1
            if hi > self.rho_inf:
                return None

        def bisect(pos, neg):
            for _ in range(200):
                mid = 0.5 * (pos + neg)
                if h(mid) < 0.0:
                    neg = mid
                else:
                    pos = mid
                if abs(pos - neg) < 1e-14 * (1.0 + mid):
                    break
            return 0.5 * (pos + neg)

        return bisect(lo, rmin), bisect(hi, rmin)


def truncation(delta):
    return 2.0 * math.sqrt(delta) + 24.0


def membrane_solve(delta, rho_inf, x, y, p):
    t_inf = rho_inf ** (2.0 / 3.0)

    def fun(t, yy, pp):
        return core_rhs(t, yy, pp[0])

    def bc(ya, yb, pp):
        force = pp[0]
        psi = math.sqrt(t_inf) * physical_w(t_inf, yb, force)
        dpsi = hoop_times_t(t_inf, yb, force) / t_inf
        ff = far_field(rho_inf, yb[0], psi, dpsi, force)
        return np.array([ya[0] + delta, ya[2], ff[0], ff[1]])

    sol = solve(fun, bc, x, y, p, SING)
    return Membrane(delta, sol.p[0], rho_inf, sol)


def membrane_cold(delta, rho_inf):
    force = delta * (1.0 + 0.1 * delta)
    t_inf = rho_inf ** (2.0 / 3.0)
    m = 60
    x = t_inf * (np.arange(m) / (m - 1)) ** 2
    a = core_coefficient(force)
    y = np.empty((3, m))
    rho = x ** 1.5
    z = -delta * np.exp(-math.sqrt(2.0) * rho)
    y[:, 0] = [z[0], -a, 0.0]
    t = x[1:]
    e = np.exp(-t * t)
    w = a * e + 0.5 * t * (1.0 - e)
    dw = -2.0 * a * t * e + 0.5 * (1.0 - e) + t * t * e
    u = (2.0 * w + t * dw) / 3.0
    y[:, 1:] = unknowns(t, z[1:], w, u, force)
    return x, y, np.array([force])


def membrane_warm(prev, delta, rho_inf):
    t_inf = rho_inf ** (2.0 / 3.0)
    ratio = delta / prev.delta
    x = extend_mesh(coarsened_mesh(prev.sol), t_inf)
    y = prev.sol.sol(np.minimum(x, prev.sol.x[-1]))
    y[0] *= ratio
    return x, y, np.array([prev.force * ratio])


def membrane_solve_depth(delta, previous=None):
    rho_inf = truncation(delta)
    if previous is not None:
        try:
            return membrane_solve(delta, rho_inf, *membrane_warm(previous, delta, rho_inf))
        except Failed:
            pass
    start = min(0.5, delta)
    first = membrane_solve(start, truncation(start), *membrane_cold(start, truncation(start)))

    def step(s, d):
        r = truncation(d)
        return membrane_solve(d, r, *membrane_warm(s, d, r))

    return march(first, delta, 1.5, lambda s: s.delta, step)


def membrane_sweep(deltas):
    out, last = [], None
    for d in deltas:
        try:
            s = membrane_solve_depth(d, last)
            last = s
            out.append(s)
        except Failed:
            out.append(None)
    return out


# ---------------------------------------------------------------- tension-field model
OUTER_LENGTH = 30.0


def closure_primitive(force, c, rho):
    a, b = force / (2.0 * PI * c), 0.5 / c
    return a * a * rho / 2.0 - rho ** 3 / 6.0 - a * b * rho ** 3 / 3.0 + b * b * rho ** 5 / 10.0


def rise(force, c, rho):
    a, b = force / (2.0 * PI * c), 0.5 / c
    return a * rho + rho * rho / 2.0 - b * rho ** 3 / 3.0


def outer_rhs(rho, y, force):
    psi, dpsi = y[1], y[2]
    zp = rho + (force / PI - rho * rho) / (2.0 * psi)
    return np.array([zp, dpsi, -dpsi / rho + psi / (rho * rho) + zp - zp * zp / (2.0 * rho)])


SING6 = np.zeros((6, 6))
SING6[:3, :3] = SING


class TF:
    def __init__(self, delta, rho_inf, sol):
        self.delta, self.rho_inf, self.sol = delta, rho_inf, sol
        self.force, self.c, self.l_inner, self.l_outer = (float(v) for v in sol.p)


def intervals(p, rho_inf):
    return (0.0, abs(p[2]) ** (2.0 / 3.0)), (p[3], rho_inf)


def tf_finish(delta, rho_inf, s, y, p):
    def fun(ss, yy, pp):
        (a0, b0), (a1, b1) = intervals(pp, rho_inf)
        l0, l1 = b0 - a0, b1 - a1
        f = np.empty_like(yy)
        f[:3] = l0 * core_rhs(a0 + ss * l0, yy[:3], pp[0])
        f[3:] = l1 * outer_rhs(a1 + ss * l1, yy[3:], pp[0])
        return f

    def bc(ya, yb, pp):
        force, c, l_i, l_o = pp
        core_y, edge_i, edge_o, far = ya[:3], yb[:3], ya[3:], yb[3:]
        t_i = abs(l_i) ** (2.0 / 3.0)
        ff = far_field(rho_inf, far[0], far[1], far[2], force)
        return np.array([
            core_y[0] + delta,
            core_y[2],
            math.sqrt(t_i) * physical_w(t_i, edge_i, force) - c,
            hoop_times_t(t_i, edge_i, force),
            edge_o[0] - edge_i[0] - (rise(force, c, l_o) - rise(force, c, l_i)),
            edge_o[1] - c,
            edge_o[2],
            c * np.log(l_o / l_i) - (closure_primitive(force, c, l_o) - closure_primitive(force, c, l_i)),
            ff[0],
            ff[1],
        ])

    sol = solve(fun, bc, s, y, p, SING6)
    q = sol.p
    if not (q[2] > 0.0 and q[3] > q[2] and q[1] > 0.0):
        raise Failed(f"non-physical state at Δ = {delta}: {q}")
    return TF(delta, rho_inf, sol)


def tf_from_axisymmetric(delta):
    axi = membrane_solve_depth(delta, None)
    zone = axi.compressive_zone()
    if zone is None:
        raise Failed(f"axisymmetric shell not compressed at Δ = {delta}")
    r1, r2 = zone
    c = 0.5 * (axi.state(r1)[2] + axi.state(r2)[2])
    rho_inf = r2 + OUTER_LENGTH
    p = np.array([axi.force, c, r1, r2])
    s = (np.arange(41) / 40.0) ** 2
    (a0, b0), (a1, b1) = intervals(p, rho_inf)
    y = np.empty((6, len(s)))
    y[:3] = axi.sol.sol(a0 + s * (b0 - a0))
    for j, rho in enumerate(a1 + s * (b1 - a1)):
        st = axi.state(rho)
        y[3:, j] = [st[0], st[2], st[4]]
    return tf_finish(delta, rho_inf, s, y, p)


def tf_continue_from(prev, delta):
    ratio = delta / prev.delta
    w = min(max((prev.delta - 2.5) / 10.0, 0.0), 1.0)
    p = np.array([
        prev.force * ratio,
        prev.c * ratio ** (0.5 * w + (1.0 - w) * 0.8),
        prev.l_inner * ratio ** (-0.5 * w),
        prev.l_outer * ratio ** (0.5 * w + (1.0 - w) * 0.5),
    ])
    rho_inf = p[3] + OUTER_LENGTH
    s = coarsened_mesh(prev.sol)
    t_old = prev.l_inner ** (2.0 / 3.0)
    t_new = p[2] ** (2.0 / 3.0)
    cs = p[1] / prev.c
    y = prev.sol.sol(s)
    ws = cs * math.sqrt(t_old / t_new)
    # Core: Z ∝ Δ and Ψ = t^{1/2} W ∝ C at the same s (s = 0 is the first node).
    z, wv, u = physical(t_old * s[1:], y[:3, 1:], prev.force)
    y[:3, 1:] = unknowns(t_new * s[1:], z * ratio, wv * ws, u * ws, p[0])
    y[0, 0] *= ratio
    y[2, 0] = 0.0
    y[3] *= ratio
    y[4] *= cs
    y[5] *= cs
    return tf_finish(delta, rho_inf, s, y, p)


def tf_solve_depth(delta, previous=None):
    if delta <= DELTA_C:
        raise Failed(f"not wrinkled at Δ = {delta}")
    if previous is not None:
        try:
            return march(previous, delta, 1.3, lambda s: s.delta, tf_continue_from)
        except Failed:
            pass
    start = delta if delta < DELTA_C + 0.1 else DELTA_C + 0.1
    first = tf_from_axisymmetric(start)
    return march(first, delta, 1.3, lambda s: s.delta, tf_continue_from)


# The tolerance of the tension field's continuation steps when TOL is tighter. With
# solve_bvp, marching at tol 1e-8 itself does not finish: from each predicted state Newton
# (8 iterations, 4 Jacobians, fixed in scipy) does not converge, solve_bvp then refines every
# interval by the residuals of that unconverged iterate (1–2 nodes each), the coarsening does
# not undo it, and the mesh grows from depth to depth (measured: 1 227 → 26 025 nodes and
# 1 → 18 s per depth over the first 8 depths, more than 30 min for the sweep). A user of
# solve_bvp does what bench/ref_ft.py does: march at a coarse tolerance, then refine each
# depth's coarse solution to TOL (Newton starts converged, so refinement follows the
# discretization error), the next depth continuing from the coarse solution.
TF_MARCH_TOL = 1e-6


def tf_refine(coarse):
    """The coarse solution `coarse` solved again at TOL from its own mesh and values."""
    return tf_finish(coarse.delta, coarse.rho_inf, coarse.sol.x, coarse.sol.y, coarse.sol.p)


def with_tol(tol, fn, *args):
    """fn(*args) with solve_bvp's tol (and the coarsening's) set to tol."""
    global TOL
    saved = TOL
    TOL = tol
    try:
        return fn(*args)
    finally:
        TOL = saved


def tf_depth_at_tol(delta, previous_coarse):
    """(the solution at `delta` at TOL, its coarse solution to continue from)."""
    march_tol = max(TOL, TF_MARCH_TOL)
    coarse = with_tol(march_tol, tf_solve_depth, delta, previous_coarse)
    return (coarse if march_tol == TOL else tf_refine(coarse)), coarse


def tf_sweep(deltas):
    out, last = [], None
    for d in deltas:
        try:
            s, last = tf_depth_at_tol(d, last)
            out.append(s)
        except Failed:
            out.append(None)
    return out


# ---------------------------------------------------------------- benchmark
def main():
    global TOL
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--out")
    ap.add_argument("--only", choices=["axisym", "tension_field"])
    ap.add_argument("--tol", type=float, default=1e-6,
                    help="solve_bvp's tol and bc_tol (default %(default)s)")
    ap.add_argument("--reference", action="store_true",
                    help="solve at the depths of bench/REFERENCE.md (by continuation) and "
                         "print the relative differences to its values, instead of timing")
    args = ap.parse_args()
    TOL = args.tol
    if args.reference:
        return reference()
    rows = {}
    models = [
        ("axisym", np.linspace(0.05, 50.0, 200), membrane_sweep,
         lambda d, s: [d, s.force]),
        ("tension_field", np.geomspace(2.6, 1000.0, 200), tf_sweep,
         lambda d, s: [d, s.force, s.l_inner, s.l_outer, s.c]),
    ]
    for name, deltas, sweep, row in models:
        if args.only and args.only != name:
            continue
        # The same grids as the Rust example (a Δ_i = a (b/a)^{i/(n−1)} there).
        if name == "tension_field":
            deltas = np.array([2.6 * (1000.0 / 2.6) ** (i / 199) for i in range(200)])
        else:
            deltas = np.array([0.05 + (50.0 - 0.05) * i / 199 for i in range(200)])
        times, last = [], None
        for _ in range(max(args.repeat, 1)):
            t0 = time.perf_counter()
            res = sweep(deltas)
            times.append(time.perf_counter() - t0)
            last = res
        failed = sum(s is None for s in last)
        rows[name] = [row(float(d), s) if s is not None else [float(d), None]
                      for d, s in zip(deltas, last)]
        print(json.dumps({"model": name, "points": len(deltas),
                          "median_s": statistics.median(times), "repeats": len(times),
                          "failed": failed}), flush=True)
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(rows, fh)


# bench/REFERENCE.md (B) and (D): independent solve_bvp computations at tol 1e-8.
REF_AXISYM = {1: 1.10797200052, 2: 2.66967567281, 4: 6.40834579865, 10: 19.8893193401,
              20: 45.3269846062}
REF_TF = {  # F, C, L_I, L_O
    3: (4.44612429255, 0.377553586483, 0.420560505848, 0.910434262316),
    5: (8.17348183336, 0.540351631543, 0.324440053283, 1.62359402872),
    10: (17.7956632315, 0.851996168722, 0.258164173834, 2.80620065464),
    100: (195.956785145, 3.17276518276, 0.108231112803, 11.1452929724),
    1000: (1986.14044702, 10.3480947793, 0.0365430895028, 37.0076501959),
}


def reference():
    prev = None
    for d, f in REF_AXISYM.items():
        s = membrane_solve_depth(float(d), prev)
        prev = s
        print(json.dumps({"model": "axisym", "delta": d, "F": s.force, "F_ref": f,
                          "rel_F": s.force / f - 1.0}))
    prev = None
    for d, (f, c, li, lo) in REF_TF.items():
        s, prev = tf_depth_at_tol(float(d), prev)
        print(json.dumps({"model": "tension_field", "delta": d, "F": s.force, "C": s.c,
                          "L_I": s.l_inner, "L_O": s.l_outer,
                          "rel_F": s.force / f - 1.0, "rel_C": s.c / c - 1.0,
                          "rel_L_I": s.l_inner / li - 1.0, "rel_L_O": s.l_outer / lo - 1.0}))


if __name__ == "__main__":
    sys.exit(main())
