#!/usr/bin/env bash
# The paper's Solo momentum experiment (Experiments, centroidal momentum; Appendix, model
# efficiency): the main table at hidden 64 x 4 layers for MS-HGNN C2, K4 and MI-HGNN over four
# seeds, then the appendix's 24 model sizes with one seed, and a report of each. Resumable: run it
# again after an interruption and finished points are skipped. Wall times on 2 cores are in
# docs/results.md.
#
#   bash scripts/solo-momentum.sh [SIZE_EPOCHS]    (default 10 epochs per size-sweep point)
# MSHGNN=path/to/mshgnn skips the release build.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${MSHGNN:-}" ]]; then
    cargo build --release --workspace --bin mshgnn
fi
bin="${MSHGNN:-${CARGO_TARGET_DIR:-target}/release/mshgnn}"
size_epochs=${1:-10}
TIMES=runs/solo-times.txt
# shellcheck source=scripts/timed.sh
source scripts/timed.sh
for m in c2 k4 mi-hgnn; do
    timed "main-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
        --out "runs/sweep-com-solo-$m" --seeds 0,5,42,3407
done
"$bin" report runs/sweep-com-solo-c2 runs/sweep-com-solo-k4 runs/sweep-com-solo-mi-hgnn \
    --out runs/report-solo
ms_sizes=16:4,16:8,32:4,32:8,64:4,64:8,96:4,128:4
mi_sizes=16:8,32:4,32:8,64:4,64:8,96:4,128:4,128:8
for m in c2 k4 mi-hgnn; do
    sizes=$ms_sizes
    [ "$m" = mi-hgnn ] && sizes=$mi_sizes
    timed "sizes-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
        --out "runs/sizes-com-solo-$m" --seeds 0 --epochs "$size_epochs" --sizes "$sizes"
done
"$bin" report runs/sizes-com-solo-c2 runs/sizes-com-solo-k4 runs/sizes-com-solo-mi-hgnn \
    --out runs/report-solo-sizes
