#!/usr/bin/env bash
# The Python benchmarks (BENCHMARKS.md, "Python"): the package and the CLI
# built in release mode, then bench/python_bench.py. Arguments go to it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --no-default-features -p drape-cli --quiet
python3 -m venv target/pybench
target/pybench/bin/pip install --quiet --disable-pip-version-check "maturin>=1.9,<2" numpy tqdm "ray>=2.9"
(cd python && ../target/pybench/bin/maturin build --release --quiet -o ../target/wheels)
target/pybench/bin/pip install --quiet --force-reinstall --no-deps target/wheels/drape-*-abi3-*.whl
target/pybench/bin/python bench/python_bench.py --cli target/release/drape "$@"
