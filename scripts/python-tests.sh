#!/usr/bin/env bash
# The Python package's tests: a venv, the wheel built by maturin, installed, and pytest
# (docs/bindings.md). The wheel builds in the `dev` profile into the workspace's target folder
# (`--profile test` would make `cargo rustc` build the module as a test harness, without its
# PyInit symbol). Cargo resolves `-p mshgnn-python`'s features apart from the workspace's
# (dev-dependencies such as cbindgen add syn features), so after `cargo test --workspace` its
# dependencies, Burn included, compile once more: docs/bindings.md, "What the wheel costs CI".
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
venv="${MSHGNN_VENV:-$target/python-venv}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "maturin>=1.5,<2" pytest numpy
# The CLI the parity test compares with: the binary `cargo test --workspace` built (CI runs this
# script after it). Built here only when missing: `-p mshgnn-trainer` resolves features apart from
# the workspace's and would compile its whole tree again.
bin="${MSHGNN_BIN:-$target/debug/mshgnn}"
[ -x "$bin" ] || cargo build --quiet --profile test -p mshgnn-trainer --bin mshgnn
rm -rf "$target/wheels"
"$venv/bin/maturin" build --quiet -m crates/python/Cargo.toml \
    -i "$venv/bin/python" --out "$target/wheels"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps \
    "$target"/wheels/mshgnn-*.whl
# pytest exits 5 when it collected no tests: that is a failure here, not a pass.
set +e
MSHGNN_BIN="$bin" "$venv/bin/python" -m pytest -q crates/python/tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "pytest collected no tests from crates/python/tests" >&2
    exit 1
fi
exit "$rc"
