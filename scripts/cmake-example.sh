#!/usr/bin/env bash
# The C++ control-loop example built the way a ROS 2 package builds it: CMake
# (crates/capi/examples/cmake/CMakeLists.txt), against the shared library, then run with the
# README's "From C++" arguments; its numbers must be the README's (docs/bindings.md).
# CMake comes from PyPI into the same venv as scripts/python-tests.sh. The library is the one
# already built (release, else the test build `cargo test --workspace` left in target/debug/deps):
# `cargo build -p mshgnn-capi` alone resolves features apart from the workspace and would compile
# Burn again.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
venv="${MSHGNN_VENV:-$target/python-venv}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "cmake>=3.16,<5"
lib="${MSHGNN_LIB_DIR:-}"
if [ -z "$lib" ]; then
    for dir in "$target/release" "$target/debug" "$target/debug/deps"; do
        if [ -f "$dir/libmshgnn_capi.so" ]; then lib="$dir"; break; fi
    done
fi
[ -n "$lib" ] || { echo "no libmshgnn_capi.so under $target: cargo build --release -p mshgnn-capi" >&2; exit 1; }
build="$target/cmake-example"
rm -rf "$build"
"$venv/bin/cmake" -S crates/capi/examples/cmake -B "$build" -DMSHGNN_LIB_DIR="$lib" >/dev/null
"$venv/bin/cmake" --build "$build" >/dev/null
"$venv/bin/python" - "$build/predict" <<'PY'
import subprocess, sys
section = open("README.md").read().split("### From C++", 1)[1].split("```")
commands, shown = section[1], section[3].removeprefix("text\n")
args = next(l for l in commands.splitlines() if l.startswith("./predict ")).split()[1:]
out = subprocess.run([sys.argv[1], *args], capture_output=True, text=True, check=True).stdout
keep = lambda text: [l for l in text.splitlines() if not l.startswith("ticks ")]
def same(a, b):
    """The same words, numbers within 1e-5 relative (another CPU's kernels round differently)."""
    a, b = a.split(), b.split()
    def eq(x, y):
        try:
            x, y = float(x), float(y)
        except ValueError:
            return x == y
        return abs(x - y) <= 1e-5 * max(abs(x), abs(y), 1e-3)
    return len(a) == len(b) and all(eq(x, y) for x, y in zip(a, b))
got, want = keep(out), keep(shown)
if len(got) != len(want) or not all(same(g, w) for g, w in zip(got, want)):
    sys.exit("the CMake-built example printed\n" + out + "the README shows\n" + shown)
print(f"cmake example: {len(keep(out))} numbers as the README shows; {out.splitlines()[-1]}")
PY
