#!/usr/bin/env bash
# The main job: train the quickstart experiment (MS-HGNN C2 on Solo centroidal momentum, data the
# tool generates itself) and evaluate it on its test split. On 2 cores: about 8 minutes for the
# first release build, then under 5 minutes of training.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p mshgnn-trainer
bin="${CARGO_TARGET_DIR:-target}/release/mshgnn"
rm -rf runs/quickstart
"$bin" train --config configs/experiments/quickstart.toml --out runs/quickstart
"$bin" eval --checkpoint runs/quickstart
