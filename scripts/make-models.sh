#!/usr/bin/env bash
# Trains the run folders shipped in models/ (models/README.md), one seed each, and keeps the
# weights a user predicts and exports with: best.bpk, the config, the standardisation, the robot
# copy and the manifest; the last epoch's weights and the optimiser state are dropped (no training
# resumes from a shipped model). Each folder's eval is written beside it as NAME.eval.json.
#
# Usage: bash scripts/make-models.sh [NAME...]   (default: all four)
# Needs the simulated stores for the sim-* models: bash scripts/make-sim-datasets.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p mshgnn-trainer
bin="${CARGO_TARGET_DIR:-target}/release/mshgnn"
declare -A config=(
  [solo-com-c2]=configs/experiments/com-solo-c2.toml
  [solo-com-k4]=configs/experiments/com-solo-k4.toml
  [sim-contact-mini_cheetah-k4]=configs/experiments/sim-contact-mini_cheetah-k4.toml
  [sim-grf-a1-c2-3d]=configs/experiments/sim-grf-a1-c2-3d.toml
)
# The contact model trains 15 epochs instead of its config's 30, to fit a session on 2 cores.
declare -A extra=(
  [sim-contact-mini_cheetah-k4]="--epochs 15"
)
names=("$@")
if [[ ${#names[@]} -eq 0 ]]; then
  names=(solo-com-c2 solo-com-k4 sim-contact-mini_cheetah-k4 sim-grf-a1-c2-3d)
fi
mkdir -p models
for name in "${names[@]}"; do
  cfg="${config[$name]:?unknown model $name}"
  out="models/$name"
  rm -rf "$out"
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$bin" train --quiet --config "$cfg" --out "$out" --seed 0 ${extra[$name]:-}
  "$bin" eval --json --checkpoint "$out" > "models/$name.eval.json"
  rm -f "$out/last.bpk" "$out/last-optim.bpk" "$out/.lock"
  echo "$name: $(( $(date +%s) - start )) s; $(du -sh "$out" | cut -f1)" >&2
done
