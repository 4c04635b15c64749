"""Shared fixtures: the repository's reference files and the `shellindent` program.

The program is found through $SHELLINDENT_BIN (set by `.ci/run`, where a missing program is
an error) or at target/release/shellindent of the repository (tests that need it are skipped
with the reason when neither exists).
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def reference(name: str):
    """A committed reference file of bench/ (independent scipy computations): a JSON
    document, or the list of records of a JSON-lines file."""
    path = REPO / "bench" / name
    text = path.read_text()
    if name.endswith(".jsonl"):
        return [json.loads(line) for line in text.splitlines() if line.strip()]
    return json.loads(text)


@pytest.fixture(scope="session")
def program():
    """Run `shellindent ARGS... --json` and return the parsed JSON."""
    env = os.environ.get("SHELLINDENT_BIN")
    if env:
        exe = Path(env)
        if not exe.is_file():
            pytest.fail(f"SHELLINDENT_BIN={env} does not exist")
    else:
        exe = REPO / "target" / "release" / "shellindent"
        if not exe.is_file():
            pytest.skip(
                "the shellindent program is not built (cargo build --release -p shellindent, "
                "or set SHELLINDENT_BIN)"
            )

    def run(*args):
        out = subprocess.run(
            [str(exe), *map(str, args), "--json"], capture_output=True, text=True, check=True
        )
        return json.loads(out.stdout)

    return run
