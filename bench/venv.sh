# Sourced by the benchmark scripts: a virtual environment with numpy and scipy at
# bench/.venv (created and filled from PyPI on first use). Sets $venv.
venv="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/.venv"
if [ ! -x "$venv/bin/python" ]; then
    "${PYTHON:-python3}" -m venv "$venv" || { echo "cannot create venv $venv" >&2; exit 1; }
fi
if ! "$venv/bin/python" -c 'import numpy, scipy' 2>/dev/null; then
    "$venv/bin/python" -m pip install --quiet --upgrade pip >/dev/null 2>&1 || true
    "$venv/bin/python" -m pip install --quiet numpy scipy || { echo "pip install numpy scipy failed" >&2; exit 1; }
fi
