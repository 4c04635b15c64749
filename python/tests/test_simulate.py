"""The thin-shell simulation from Python: the program's output for the same configuration,
the theory's force (an independent model), the files, bad configurations."""

import json
from pathlib import Path

import numpy as np
import pytest

import shellindent as si
from conftest import REPO

EXAMPLE = REPO / "examples" / "small_indentation.toml"
# examples/small_indentation.toml as a dict.
SMALL = {
    "mesh": {"cap_angle": 0.25, "h_min": 2e-3, "h_max": 2e-2, "r_fine": 1e-2},
    "indent": {"depth": 2e-3, "steps": 4},
}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("small")
    seen = []
    run = si.simulate(SMALL, out=out, progress=lambda *a: seen.append(a))
    return run, out, seen


def test_steps_and_progress(small):
    run, _, seen = small
    assert list(run.step) == [0, 1, 2, 3, 4]
    assert run.depth == pytest.approx([0, 5e-4, 1e-3, 1.5e-3, 2e-3], abs=1e-15)
    assert [s[0] for s in seen] == [0, 1, 2, 3, 4] and all(s[1] == 4 for s in seen)
    assert [s[3] for s in seen] == list(run.force)
    assert all(n["status"] == "Converged" for n in run.newton)
    assert run.nodes > 100 and run.config["indent"]["steps"] == 4


def test_force_against_the_theory(small):
    """The simulated shell is the paper's (τ ≈ 52.45): at δ = 2 mm (Δ = 0.42, below the
    onset of wrinkling) its force is the axisymmetric theory's with bending, up to the
    mesh's error (measured 0.40 % on this coarse mesh; at the first steps, δ ≤ 1 mm, the
    coarse mesh is 2–4 % low, which is the simulator's matter, not this package's)."""
    run, _, _ = small
    theory = si.curve(float(run.depth[-1]))
    assert run.force[-1] == pytest.approx(theory.force, rel=0.01)
    assert run.force[0] == pytest.approx(0.0, abs=1e-6)


@pytest.fixture(scope="module")
def program_run(tmp_path_factory):
    """The TOML example through the program."""
    import os
    import subprocess

    exe = os.environ.get("SHELLINDENT_BIN") or str(REPO / "target" / "release" / "shellindent")
    if not Path(exe).is_file():
        pytest.skip("the shellindent program is not built")
    out = tmp_path_factory.mktemp("program")
    subprocess.run([exe, "simulate", str(EXAMPLE), "--out", str(out)], check=True,
                   capture_output=True)
    return out


def test_the_same_as_the_program(small, program_run):
    """force.csv, wrinkles.csv and the per-ring tables equal to the last byte."""
    run, out, _ = small
    names = ["force.csv", "wrinkles.csv"] + [
        f"{kind}_{k:04d}.csv" for kind in ("profile", "spectrum") for k in range(5)
    ]
    for name in names:
        assert (out / name).read_bytes() == (program_run / name).read_bytes(), name
    prog = np.loadtxt(program_run / "force.csv", delimiter=",", skiprows=1)
    assert list(prog[:, 2]) == list(run.force)


def test_the_measurements_are_the_programs_wrinkles_csv(small, program_run):
    """The arrays of the run are the columns of the program's wrinkles.csv (printed with 10
    significant digits: equal to 5e-10 relative); empty cells are NaN. The dimensionless
    columns are the SI ones through the package's Scales."""
    run, _, _ = small
    import csv

    with open(program_run / "wrinkles.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(run.step)

    def col(name, kind=float):
        if kind is bool:
            return np.array([r[name] == "true" for r in rows])
        return np.array([float(r[name]) if r[name] else np.nan for r in rows])

    close = dict(rtol=5e-10, atol=0, equal_nan=True)
    table = run.wrinkles_table()
    for name, mine in [
        ("step", "step"), ("depth (m)", "depth"), ("Delta", "delta"), ("force (N)", "force"),
        ("F", "force_dimensionless"), ("m", "wrinkle_number"),
        ("m power fraction", "wrinkle_number_fraction"), ("amplitude (m)", "amplitude"),
        ("amplitude/t", "amplitude_over_thickness"),
        ("r of largest amplitude (m)", "amplitude_radius"),
        ("L_I envelope (m)", "l_inner_envelope"), ("L_O envelope (m)", "l_outer_envelope"),
        ("L_I hoop (m)", "l_inner_hoop"), ("L_O hoop (m)", "l_outer_hoop"),
        ("stretching energy (J)", "membrane_energy"), ("bending energy (J)", "bending_energy"),
        ("gas work (J)", "gas_work"), ("lowest eigenvalue (Pa/m)", "lowest_eigenvalue"),
        ("lowest mode m", "lowest_mode_m"),
    ]:
        assert np.allclose(table[mine].astype(float), col(name), **close), name
    assert (run.stable == col("stable", bool)).all() and (run.switched == col("switched branch", bool)).all()
    sc = si.Scales()  # the example's shell is the paper's (the defaults)
    assert np.allclose(run.delta, sc.depth_to_dimensionless(run.depth), rtol=1e-15, atol=0)
    assert np.allclose(run.force_dimensionless, sc.force_to_dimensionless(run.force), rtol=1e-15)
    unit = sc.energy_to_si(1.0)
    assert np.allclose(col("gas work/(p l_p^4/R)"), run.gas_work / unit, **close)
    assert np.allclose(col("stretching energy/(p l_p^4/R)"), run.membrane_energy / unit, **close)
    # Before any onset the envelope's zone is the ring mesh's imprint, left out.
    assert run.onset is None and np.isnan(run.l_inner_envelope).all()
    assert (run.amplitude_over_thickness == run.amplitude / 0.3e-3).all()


def test_files_written(small):
    run, out, _ = small
    names = {Path(p).name for p in run.written}
    assert {"force.csv", "wrinkles.csv", "profile_0004.csv", "spectrum_0004.csv",
            "simulation.pvd", "summary.json", "step_0004.vtu"} <= names
    assert all(Path(p).is_file() for p in run.written)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "converged" and len(summary["steps"]) == 5


def test_a_toml_file_is_the_same_as_its_dict(small):
    run, _, _ = small
    again = si.simulate(EXAMPLE, progress=False)
    assert list(again.force) == list(run.force) and again.written == ()


@pytest.mark.parametrize(
    "config, needle",
    [
        ({"mesh": {"cap_anglee": 0.25}}, "unknown field `cap_anglee`"),
        ({"shell": {"young": -1.0}}, "shell.young"),
        ({"indent": {"steps": "four"}}, "`indent.steps`"),
        ({"indent": {"steps": None}}, "`indent.steps` = None"),
        ({"shell": {"young": float("nan")}}, "`shell.young`"),
    ],
)
def test_bad_configuration_is_a_value_error(config, needle):
    with pytest.raises(ValueError) as e:
        si.simulate(config, progress=False)
    msg = str(e.value)
    assert needle in msg and "\n" not in msg, msg


def test_a_missing_file():
    with pytest.raises(FileNotFoundError):
        si.simulate(REPO / "examples" / "no_such.toml")


def test_wrinkle_measurements_below_the_onset(small):
    """Δ ≤ 0.42, far below the onset Δ_c ≈ 2.48: the averaged hoop stress has no
    compressive zone, every state is stable (lowest Hessian eigenvalue > 0), no branch
    switch, no onset; the azimuthal envelope is the mesh's imprint, far below t."""
    run, _, _ = small
    assert np.isnan(run.l_inner_hoop).all() and np.isnan(run.l_outer_hoop).all()
    assert run.onset is None and not run.switched.any()
    # every state is stable (the Cholesky certificate of each solve); the eigenvalues the
    # tracking computed (it skips states far below the predicted onset) are all positive
    assert run.stable.all()
    lam = run.lowest_eigenvalue[~np.isnan(run.lowest_eigenvalue)]
    assert lam.size >= 1 and (lam > 0).all(), run.lowest_eigenvalue
    assert (run.amplitude < 0.1 * 0.3e-3).all()


def test_energy_balance(small):
    """At fixed pressure the indenter's work is the change of U_el − pV:
    ∫f dδ = ΔU_membrane + ΔU_bending + p(V_infl − V), the last the measured gas work.
    Trapezoidal ∫f dδ over the 4 steps; measured agreement 0.30 % (the rule's error on a
    slightly convex f)."""
    run, _, _ = small
    work = np.sum(np.diff(run.depth) * (run.force[1:] + run.force[:-1]) / 2)
    elastic = run.membrane_energy + run.bending_energy
    assert work == pytest.approx(elastic[-1] - elastic[0] + run.gas_work[-1], rel=0.01)
    assert run.gas_work[0] == 0.0 and (np.diff(run.gas_work) > 0).all()
