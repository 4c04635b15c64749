"""The fit of a measured force curve from Python: parameters given back from curves of
independent truth (the committed scipy references of the membrane and tension-field forces;
the closed-form linear stiffness of the shell with bending), the coverage of its intervals
under noise, the program's `shellindent fit --json` on the same input, bad input.

Every fit of this module shares one folder of model tables (built on first use, ~1 s for the
membrane and tension-field tables, a few seconds for the tables with bending), which the
program then reads: the package and the program fit with the same tables."""

import math
import os
import subprocess

import numpy as np
import pytest

import shellindent as si
from conftest import REPO, reference


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("fit-tables")


# A shell whose δ/R stays ≤ 0.01 up to Δ = 1000: p = 1 kPa, R = 1 mm, Et = 100 kN/m
# (pR/Et = 1e-5; ℓ_p² = pR³/Et = 1e-11 m²).
P, R, Y = 1e3, 1e-3, 1e5
LP2 = P * R**3 / Y


def scipy_points():
    """(Δ, F) of the independent scipy computations (bench/ref_axisym.py, bench/ref_ft.py):
    the axisymmetric membrane at Δ = 1, 2 and its onset Δ_c, the tension field at
    Δ = 3 ... 1000."""
    ax = reference("ref_axisym_default.json")
    ft = reference("ref_ft_default.jsonl")
    pts = [(1.0, ax["F"]["1"]), (2.0, ax["F"]["2"]), (ax["Delta_c"], ax["F_c"])]
    pts += [(r["Delta"], r["F"]) for r in ft]
    return np.array(pts), ax["Delta_c"]


def si_curve(delta, force):
    """SI depth (m) and force (N) of a dimensionless curve of the shell (P, R, Y):
    δ = Δℓ_p²/R, f = pℓ_p²F (SI eq. ndim:p>0)."""
    return np.asarray(delta) * LP2 / R, np.asarray(force) * P * LP2


def test_the_scipy_curve_gives_back_p_and_et(cache):
    """The membrane limit (no thickness) on the scipy forces, noiseless: p and Et within the
    model's stated interpolation error (relative in f; measured 5e-10 and 1.4e-6 against
    its 2.6e-5), the onset where scipy has it, the regimes of the paper."""
    pts, delta_c = scipy_points()
    d, f = si_curve(pts[:, 0], pts[:, 1])
    r = si.fit(d, f, radius=R, cache=cache)
    tol = r.interpolation_error
    assert 0 < tol < 1e-4
    assert r.pressure == pytest.approx(P, rel=tol)
    assert r.stretching == pytest.approx(Y, rel=tol)
    assert r.tau is None and r.young is None and r.offset == 0.0
    assert r.l_p == pytest.approx(math.sqrt(LP2), rel=tol)
    assert r.onset_depth == pytest.approx(delta_c * LP2 / R, rel=tol)
    assert list(r.regime) == ["axisymmetric"] * 3 + ["wrinkled"] * 4 + ["isometry"]
    assert r.delta == pytest.approx(pts[:, 0], rel=tol)
    assert set(r.estimates) == {"pressure", "stretching"} and r.dof == 6
    e = r.estimates["pressure"]
    assert (e.name, e.unit, e.value) == ("pressure", "Pa", r.pressure)
    assert np.abs(r.residual / f).max() < tol
    assert r.correlation.shape == (2, 2) and r.correlation[0, 0] == pytest.approx(1.0)


def test_the_linear_stiffness_gives_back_et(cache):
    """With a thickness, in the linear regime f = k(τ) pRδ, k(τ) = π s/artanh s,
    s = (1 − 16/τ²)^{1/2} (the closed form of the bending module): Et from a curve of the
    closed form, p held. τ = e⁴ is a node of the tables; below their first depth, Δ = 1e-3,
    the model runs linearly in Δ from k(τ), so at Δ ≤ 1e-5 it is k(τ) to O(1e-2) of its
    excess at 1e-3: measured |Et/Et₀ − 1| = 1.7e-5 (τ 1.7e-5); tolerance 3× that."""
    nu, t, y0 = 0.3, 3e-4, 2.1e7
    tau = math.exp(4.0)
    p = tau * y0 * t / (math.sqrt(12 * (1 - nu * nu)))  # R = 1 m
    s = math.sqrt(1 - 16 / tau**2)
    k = math.pi * s / math.atanh(s)
    depth = np.linspace(1e-6, 1e-5, 10) * p / y0  # Δ ℓ_p²/R with R = 1
    r = si.fit(depth, k * p * depth, radius=1.0, thickness=t, unknowns="Et", pressure=p, cache=cache)
    assert r.stretching == pytest.approx(y0, rel=5e-5)
    assert r.tau == pytest.approx(tau, rel=5e-5)
    assert r.young == pytest.approx(y0 / t, rel=5e-5)
    assert r.pressure == pytest.approx(p, rel=1e-15)  # held: exp(ln p)
    assert set(r.estimates) == {"stretching"}
    assert (r.regime == "linear").all()


def membrane_curve():
    """A dense curve of the package's own models (membrane below the onset, tension field
    above), 40 depths Δ = 1 ... 60, in SI units."""
    dm = np.geomspace(1.0, 2.5, 15)
    dt = np.geomspace(2.6, 60.0, 25)
    fm = si.axisym(dm).force
    ft = si.tension_field(dt).force
    return si_curve(np.concatenate([dm, dt]), np.concatenate([fm, ft]))


@pytest.mark.parametrize("noise", ["uniform, estimated", "relative, given"])
def test_the_intervals_cover_the_truth(noise, cache):
    """Gaussian noise on the force, 100 seeds: the 95 % intervals (profile and covariance)
    of p and Et hold the true values in about 95 % of the curves. Uniform noise of 0.1 % of
    the largest force with the scatter estimated from the residuals (the fit's assumption
    then), or 1 % relative noise with its σ given. Measured over 200 seeds: 183 to 193 of
    200. Asserted: at least 85 of 100 (a true 95 % interval falls below that with probability
    ~1e-5; an interval 2.4 times too narrow, as with 1 % relative noise and no σ given,
    covers ~60 %)."""
    d, f0 = membrane_curve()
    truth = {"pressure": P, "stretching": Y}
    cover = {k: [0, 0] for k in truth}
    for seed in range(100):
        rng = np.random.default_rng(seed)
        if noise.startswith("uniform"):
            f, kw = f0 + 1e-3 * f0.max() * rng.standard_normal(f0.size), {}
        else:
            sigma = 0.01 * f0
            f, kw = f0 + sigma * rng.standard_normal(f0.size), dict(sigma=sigma)
        r = si.fit(d, f, radius=R, cache=cache, **kw)
        for name, e in r.estimates.items():
            lo, hi = e.profile_interval
            cover[name][0] += lo < truth[name] < hi
            lo, hi = e.covariance_interval
            cover[name][1] += lo < truth[name] < hi
    for name, (prof, cov) in cover.items():
        assert prof >= 85 and cov >= 85, (name, prof, cov)


def test_given_uncertainties(cache):
    """With σ per point, the normalized residuals are residual/σ and χ² their sum of
    squares."""
    d, f0 = membrane_curve()
    sigma = 0.01 * f0
    f = f0 + sigma * np.random.default_rng(7).standard_normal(f0.size)
    r = si.fit(d, f, sigma=sigma, radius=R, cache=cache)
    assert r.sigma_given
    assert r.normalized_residual == pytest.approx(r.residual / sigma, rel=1e-12)
    assert r.chi2 == pytest.approx(np.sum(r.normalized_residual**2), rel=1e-12)
    assert r.reduced_chi2 == pytest.approx(r.chi2 / r.dof, rel=1e-15)


def program_exe():
    exe = os.environ.get("SHELLINDENT_BIN") or str(REPO / "target" / "release" / "shellindent")
    if not os.path.isfile(exe):
        pytest.skip("the shellindent program is not built")
    return exe


def write_csv(path, *columns):
    with open(path, "w") as fh:
        for row in zip(*columns):
            fh.write(",".join(repr(float(v)) for v in row) + "\n")


def same(a, b):
    """Equal numbers (the same code on the same tables and the same bits in)."""
    return a == b or (a is None and b is None)


@pytest.mark.parametrize("case", ["membrane", "bending"])
def test_the_same_as_the_program(case, cache, tmp_path):
    """The program's `fit --json` on the same numbers, written with repr (which reads back
    to the same bits), with the same tables: every number equal."""
    exe = program_exe()
    if case == "membrane":
        pts, _ = scipy_points()
        d, f = si_curve(pts[:, 0], pts[:, 1])
        kw, args, sigma = dict(radius=R), ["--radius", repr(R)], None
    else:
        # The paper's shell (τ ≈ 52.5) across its onset, 1 % noise, σ given, δ₀ fitted.
        d = np.linspace(1e-3, 4e-2, 30)
        c = si.curve(d)
        sigma = 0.01 * c.force
        f = c.force + sigma * np.random.default_rng(3).standard_normal(d.size)
        d = d + 2e-4
        kw = dict(radius=1.0, thickness=3e-4, sigma=sigma, unknowns=("p", "Et", "offset"))
        args = ["--radius", "1", "--thickness", "0.0003", "--sigma-column", "3",
                "--fit", "p,Et,offset"]
    r = si.fit(d, f, cache=cache, **kw)
    data = tmp_path / "curve.csv"
    write_csv(data, d, f, *([] if sigma is None else [sigma]))
    out = subprocess.run(
        [exe, "fit", str(data), "--depth-unit", "m", "--force-unit", "N", *args,
         "--cache-dir", str(cache), "--json"],
        capture_output=True, text=True, check=True,
    )
    import json

    prog = json.loads(out.stdout)["fit"]
    for key in ["pressure", "stretching", "young", "offset", "tau", "l_p", "chi2", "dof",
                "reduced_chi2", "residual_scatter", "sigma_given", "iterations", "evaluations",
                "interpolation_error", "onset_depth"]:
        assert same(getattr(r, key), prog[key]), key
    assert tuple(prog["warnings"]) == r.warnings
    assert np.array_equal(r.correlation, np.array(prog["correlation"]))
    assert [e["name"] for e in prog["estimates"]] == list(r.estimates)
    for e in prog["estimates"]:
        mine = r.estimates[e["name"]]
        assert (mine.value, mine.standard_error) == (e["value"], e["standard_error"])
        assert mine.covariance_interval == (e["covariance_interval"]["lo"], e["covariance_interval"]["hi"])
        pi = e["profile_interval"]
        assert mine.profile_interval == (None if pi is None else (pi["lo"], pi["hi"]))
    for key in ["depth", "force", "model", "residual", "normalized_residual", "delta"]:
        assert np.array_equal(getattr(r, key), np.array([p[key] for p in prog["points"]])), key
    assert list(r.regime) == [p["regime"] for p in prog["points"]]
    if case == "bending":
        assert r.offset == pytest.approx(2e-4, abs=2e-4)  # a sanity check of the case


D3 = [1e-3, 2e-3, 3e-3]
F3 = [1.0, 2.0, 3.0]


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(depth=[2e-3, 1e-3, 3e-3]), "data:2: the depth 0.001 is not larger than the previous one, 0.002 (depths must increase)"),
        (dict(force=[1.0, -2.0, 3.0]), "data:2: the force -2 is negative"),
        (dict(depth=[1e-3, float("nan"), 3e-3]), "data:2: column 1 (depth): NaN is not a finite number"),
        (dict(sigma=[1.0, 0.0, 1.0]), "data:2: the uncertainty 0 must be > 0"),
        (dict(force=[1.0, 2.0]), "force has 2 points and depth 3"),
        (dict(radius=-1.0), "radius = -1 must be a finite number > 0"),
        (dict(poisson=0.6), "poisson = 0.6 must lie in (-1, 0.5)"),
        (dict(thickness=2.0), "thickness = 2 m must be < the radius R = 1 m"),
        (dict(unknowns="p,q"), "`q` is not one of p, Et, offset"),
        (dict(unknowns="Et"), "p is not fitted: give its value with pressure="),
        (dict(young=7e10), "young needs thickness"),
        (dict(join="jump"), "join = `jump` is not one of continuous, switch"),
        (dict(onset_delta=3.0), "onset_delta needs thickness"),
        (dict(thickness=1e-3, onset_delta=5.0), "the onset Δ_j = 5 must lie in [2.5196, 4.45]"),
        (dict(depth=[0.3, 0.4, 0.5]), "every depth lies outside the shallow-shell theory"),
        (dict(force=[0.0, 0.0, 0.0]), "every force is zero: nothing to fit"),
        (dict(unknowns=(), pressure=1e5, stretching=2e7), "nothing to fit"),
    ],
)
def test_bad_input_is_a_value_error(kwargs, needle, cache):
    args = dict(depth=D3, force=F3, radius=1.0, cache=cache)
    args.update(kwargs)
    with pytest.raises(ValueError) as e:
        si.fit(args.pop("depth"), args.pop("force"), **args)
    msg = str(e.value)
    assert needle in msg and "\n" not in msg, msg


def test_a_bad_point_has_the_programs_message(tmp_path, cache):
    """The same decreasing depth through the program: its message, the file's name in place
    of `data`."""
    exe = program_exe()
    data = tmp_path / "bad.csv"
    write_csv(data, [1e-3, 5e-4], [1.0, 2.0])
    out = subprocess.run([exe, "fit", str(data), "--depth-unit", "m", "--force-unit", "N",
                          "--radius", "1", "--json"], capture_output=True, text=True)
    assert out.returncode != 0
    with pytest.raises(ValueError) as e:
        si.fit([1e-3, 5e-4], [1.0, 2.0], radius=1.0, cache=cache)
    assert out.stderr.strip() == f"error: {data}:{str(e.value)[len('data:'):]}"
