#!/usr/bin/env bash
# The baselines against PyTorch in one sitting (docs/performance.md, "The baselines against
# PyTorch"): ROUNDS alternating rounds (default 8) of scripts/bench-torch-baselines.py and
# `mshgnn bench` on the contact CNN (batch 30) and the momentum MLP (batch 256), two threads on
# both sides, then every round's ratios and their ranges and medians as a markdown table.
#
#     PYTHON=/path/to/venv/bin/python bash scripts/bench-vs-torch.sh
#
# PYTHON (default python3) must import torch: `pip install torch` (PyPI's wheel, CUDA packages
# and all, runs on the CPU; about 1.5 GB). MSHGNN=path/to/mshgnn skips the release build. The
# rounds' JSON goes to $OUT (default runs/bench-vs-torch). On a shared or virtual machine the
# rates drift from minute to minute: compare within a round, and read the medians.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${MSHGNN:-}" ]]; then
    cargo build --release --bin mshgnn
fi
bin="${MSHGNN:-${CARGO_TARGET_DIR:-target}/release/mshgnn}"
py="${PYTHON:-python3}"
rounds="${ROUNDS:-8}"
out="${OUT:-runs/bench-vs-torch}"
mkdir -p "$out"
"$py" -c "import torch" || {
    echo "bench-vs-torch: $py cannot import torch (pip install torch)" >&2
    exit 2
}
for r in $(seq 1 "$rounds"); do
    echo "round $r of $rounds" >&2
    "$py" scripts/bench-torch-baselines.py --threads 2 --rounds 60 --json >"$out/torch-$r.json"
    "$bin" bench --config configs/experiments/sim-contact-mini_cheetah-cnn.toml --batch 30 \
        --backend flex --infer-threads 2 --steps 60 --json >"$out/cnn-$r.json"
    "$bin" bench --config configs/experiments/com-solo-mlp.toml --batch 256 \
        --backend flex --infer-threads 2 --steps 300 --json >"$out/mlp-$r.json"
done
python3 - "$out" "$rounds" <<'EOF'
import json
import statistics
import sys

out, rounds = sys.argv[1], int(sys.argv[2])
# (figure, model, torch's key, mshgnn's key)
figures = [
    ("CNN training windows/s, batch 30", "cnn", "train_samples_per_s", "train_samples_per_s"),
    ("CNN inference windows/s, batch 30", "cnn", "infer_samples_per_s", "infer_samples_per_s"),
    ("MLP training samples/s, batch 256", "mlp", "train_samples_per_s", "train_samples_per_s"),
    ("MLP inference samples/s, batch 256", "mlp", "infer_samples_per_s", "infer_samples_per_s"),
]
rows = {f[0]: ([], []) for f in figures}
for r in range(1, rounds + 1):
    torch = {row["model"]: row for row in json.load(open(f"{out}/torch-{r}.json"))["rows"]}
    ours = {m: json.load(open(f"{out}/{m}-{r}.json")) for m in ("cnn", "mlp")}
    for name, model, tk, ok in figures:
        rows[name][0].append(torch[model][tk])
        rows[name][1].append(ours[model][ok])


def span(v):
    return f"{min(v):,.0f}-{max(v):,.0f} ({statistics.median(v):,.0f})"


print(f"{rounds} alternating rounds: range (median)\n")
print("| figure | PyTorch | mshgnn | mshgnn / PyTorch, per round |")
print("| --- | --- | --- | --- |")
for name, _, _, _ in figures:
    t, o = rows[name]
    ratios = [b / a for a, b in zip(t, o)]
    print(f"| {name} | {span(t)} | {span(o)} | {min(ratios):.2f}-{max(ratios):.2f}x "
          f"(median {statistics.median(ratios):.2f}x) |")
EOF
