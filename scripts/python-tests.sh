#!/usr/bin/env bash
# The Python package's suite: a fresh virtual environment, the package built into it from
# python/ (as a user installs it), its pytest suite and the quickstart notebook.
#   scripts/python-tests.sh            # venv in target/py-venv
#   PY_VENV=/tmp/v scripts/python-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${PY_VENV:-target/py-venv}"
mkdir -p "$(dirname "$venv")"
venv="$(cd "$(dirname "$venv")" && pwd)/$(basename "$venv")"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
# the test extras: pytest, pandas, dask.distributed, nbclient, ipykernel, matplotlib
"$venv/bin/python" -m pip install -q "./python[test]"
# the notebook's kernel is this environment's python
export PATH="$venv/bin:$PATH"
export CASCADE_BIN="${CASCADE_BIN:-$PWD/target/release/cascade}"
# from the repository's root: run in python/, the source folder (without its compiled
# module) would shadow the installed package
"$venv/bin/python" -m pytest -q python/tests
