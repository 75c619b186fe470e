#!/usr/bin/env bash
# The paper's Solo momentum baselines (Experiments, centroidal momentum): MLP, MLP-Aug C2 and K4,
# EMLP C2 and K4 at the main table's width (128 x 3 hidden layers) over the four seeds, then one
# report beside the graph models of scripts/solo-momentum.sh; with `sizes`, the MLP and MLP-Aug at the
# widths 64, 128, 256 and 512 and the EMLP at 128, 256 and 512 (one seed, as the appendix's table),
# and a report of every size sweep for the model-efficiency figure; with `longer`, every model of
# the main table (graph models included) at seed 0 for LONGER_EPOCHS (default 100) epochs, to see
# how much of the gap to the paper's figures is training length; with `protocol`, the five baselines
# at the reference's protocol: up to PROTOCOL_EPOCHS (default 600) epochs with early stopping,
# patience max(10, 0.2 x epochs), four seeds, on the fused engine (their host pass). Resumable like
# the other scripts. Wall times on 2 cores are in docs/results.md.
#
#   bash scripts/solo-baselines.sh [main] [sizes] [longer] [protocol]   (default: main)
# MSHGNN=path/to/mshgnn skips the release build; SIZE_EPOCHS (default 10) for the sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${MSHGNN:-}" ]]; then
    cargo build --release --workspace --bin mshgnn
fi
bin="${MSHGNN:-${CARGO_TARGET_DIR:-target}/release/mshgnn}"
steps=("$@")
[[ ${#steps[@]} -eq 0 ]] && steps=(main)
models=(mlp mlp-aug-c2 mlp-aug-k4 emlp-c2 emlp-k4)
TIMES=runs/solo-times.txt
# shellcheck source=scripts/timed.sh
source scripts/timed.sh
for step in "${steps[@]}"; do
    case $step in
    main)
        for m in "${models[@]}"; do
            timed "main-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
                --out "runs/sweep-com-solo-$m" --seeds 0,5,42,3407 --backend flex
        done
        graphs=(runs/sweep-com-solo-c2 runs/sweep-com-solo-k4 runs/sweep-com-solo-mi-hgnn)
        "$bin" report "${graphs[@]}" "${models[@]/#/runs/sweep-com-solo-}" \
            --out runs/report-solo-baselines
        ;;
    sizes)
        # The appendix's second model-efficiency table: the MLPs at 64 to 512, the EMLPs from 128.
        for m in "${models[@]}"; do
            sizes=64:3,128:3,256:3,512:3
            [[ $m == emlp-* ]] && sizes=128:3,256:3,512:3
            timed "sizes-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
                --out "runs/sizes-com-solo-$m" --seeds 0 --epochs "${SIZE_EPOCHS:-10}" \
                --sizes "$sizes" --backend flex
        done
        graphs=(runs/sizes-com-solo-c2 runs/sizes-com-solo-k4 runs/sizes-com-solo-mi-hgnn)
        "$bin" report "${graphs[@]}" "${models[@]/#/runs/sizes-com-solo-}" \
            --out runs/report-solo-sizes-baselines
        ;;
    longer)
        # Equal, longer training for all eight models: the graph models on the fused engine, the
        # baselines on Flex (as in `main`).
        all=(c2 k4 mi-hgnn "${models[@]}")
        for m in "${all[@]}"; do
            backend=()
            [[ $m == *mlp* ]] && backend=(--backend flex)
            timed "longer-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
                --out "runs/longer-com-solo-$m" --seeds 0 --epochs "${LONGER_EPOCHS:-100}" \
                "${backend[@]}"
        done
        "$bin" report "${all[@]/#/runs/longer-com-solo-}" --out runs/report-solo-longer
        ;;
    protocol)
        epochs=${PROTOCOL_EPOCHS:-600}
        patience=$((epochs / 5 > 10 ? epochs / 5 : 10))
        for m in "${models[@]}"; do
            timed "protocol-$m" "$bin" sweep --config "configs/experiments/com-solo-$m.toml" \
                --out "runs/protocol-com-solo-$m" --seeds "${PROTOCOL_SEEDS:-0,5,42,3407}" \
                --epochs "$epochs" --patience "$patience"
        done
        "$bin" report "${models[@]/#/runs/protocol-com-solo-}" --out runs/report-solo-protocol
        "$bin" report "${models[@]/#/runs/protocol-com-solo-}" --weights best \
            --out runs/report-solo-protocol-best
        ;;
    *)
        echo "solo-baselines: unknown step $step (main sizes longer protocol)" >&2
        exit 2
        ;;
    esac
done
