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


def test_the_same_as_the_program(small, tmp_path):
    """The TOML example through the program: force.csv equal to the last bit."""
    import os
    import subprocess

    run, out, _ = small
    exe = os.environ.get("SHELLINDENT_BIN") or str(REPO / "target" / "release" / "shellindent")
    if not Path(exe).is_file():
        pytest.skip("the shellindent program is not built")
    subprocess.run([exe, "simulate", str(EXAMPLE), "--out", str(tmp_path)], check=True,
                   capture_output=True)
    assert (out / "force.csv").read_text() == (tmp_path / "force.csv").read_text()
    prog = np.loadtxt(tmp_path / "force.csv", delimiter=",", skiprows=1)
    assert list(prog[:, 2]) == list(run.force)


def test_files_written(small):
    run, out, _ = small
    names = {Path(p).name for p in run.written}
    assert {"force.csv", "simulation.pvd", "summary.json", "step_0004.vtu"} <= names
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
    assert (run.lowest_eigenvalue > 0).all()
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
