#!/usr/bin/env bash
# Every test: the Rust workspace's, then the Python package's (built into a
# virtual environment under target/, pytest). One command, as the README says.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace

# The Python package: maturin builds the extension (dev profile, which
# reuses the dependencies the Rust tests just built) into target/pyenv.
bash python/setup-venv.sh target/pyenv
(cd python && VIRTUAL_ENV="$PWD/../target/pyenv" ../target/pyenv/bin/maturin develop --quiet)
target/pyenv/bin/python -m pytest -q python/tests
