#!/usr/bin/env bash
# Every test: the Rust workspace's, then the Python package's. One command,
# as the README says.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace

# The Python package, as maturin would lay it out, in target/pypkg: its
# Python files and the extension built with the test profile, so that it
# reuses what it can of what `cargo test` just compiled (maturin's own dev
# build compiled every dependency again). Its tools come from a virtual environment,
# target/pyenv, made on first use.
bash python/setup-venv.sh target/pyenv
# The whole workspace's libraries and tests are named so that features resolve
# as they did for `cargo test`: only the extension and pyo3 are new.
PYO3_BUILD_EXTENSION_MODULE=1 PYO3_PYTHON="$PWD/target/pyenv/bin/python" cargo build --quiet --profile test --workspace --lib --tests
rm -rf target/pypkg && mkdir -p target/pypkg
mkdir target/pypkg/drape
# The package's own files only: not an extension a maturin build left there.
cp python/drape/*.py python/drape/*.pyi python/drape/py.typed target/pypkg/drape/
cp target/debug/lib_drape.so target/pypkg/drape/_drape.abi3.so
# The package's metadata must still make a source distribution.
(cd python && ../target/pyenv/bin/maturin sdist --out ../target/pypkg/sdist > ../target/pypkg/sdist.log 2>&1) || { cat target/pypkg/sdist.log; exit 1; }
PYTHONPATH="$PWD/target/pypkg" target/pyenv/bin/python -m pytest -q -p no:cacheprovider python/tests
