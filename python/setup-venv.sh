#!/usr/bin/env bash
# A virtual environment at $1 with what the Python package's build and
# tests need: maturin, numpy, pytest, tqdm and Ray (the batch tests).
# Concurrent calls wait for each other (CI starts one early, in the background).
set -euo pipefail
venv="$1"
mkdir -p "$(dirname "$venv")"
if command -v flock >/dev/null; then
  exec 9>"$venv.lock"
  flock 9
fi
if [ ! -x "$venv/bin/maturin" ] || ! "$venv/bin/python" -c "import numpy, pytest, ray, tqdm" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.9,<2" numpy pytest tqdm "ray>=2.9"
fi
