#!/usr/bin/env bash
# The paper's contact and GRF experiments on the simulated sets (scripts/make-sim-datasets.sh):
# MS-HGNN C2, K4 and MI-HGNN on Mini-Cheetah contact with the contact seeds, the four GRF models on
# A1 with the GRF seeds, the sample-efficiency sweep on contact (seed 3407), a report of each, and
# last the full-size K4 contact run on every window. Resumable: run it again after an interruption
# and finished points are skipped, a killed run resumes. Wall times on 2 cores are in docs/results.md.
#
#   bash scripts/sim-experiments.sh [STEP...]   steps: contact grf ratios baselines
#                                                baseline-ratios baseline-protocol full
#                                                (default: contact grf ratios full)
# MSHGNN=path/to/mshgnn skips the release build. The baselines step trains the CNN, CNN-Aug and
# ECNN on the contact set with seeds $BASELINE_SEEDS (default 0,5,42,3407) and at most
# $BASELINE_EPOCHS epochs (default: the configs'), on Burn's Flex backend (its convolutions are
# far faster than NdArray's; docs/performance.md); baseline-ratios sweeps their training ratios
# with the same epochs. baseline-protocol runs the reference's protocol for them on the fused
# engine: up to $PROTOCOL_EPOCHS (default 60) epochs, patience max(10, 0.2 x epochs), four seeds,
# and their sample-efficiency rows at the same settings (seed 3407).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${MSHGNN:-}" ]]; then
    cargo build --release --workspace --bin mshgnn
fi
bin="${MSHGNN:-${CARGO_TARGET_DIR:-target}/release/mshgnn}"
steps=("$@")
[[ ${#steps[@]} -eq 0 ]] && steps=(contact grf ratios full)
if [[ ! -d datasets/generated/mini_cheetah-contact-sim || ! -d datasets/generated/a1-grf-sim ]]; then
    MSHGNN="$bin" bash scripts/make-sim-datasets.sh
fi
TIMES=runs/sim-times.txt
# shellcheck source=scripts/timed.sh
source scripts/timed.sh
contact=(c2 k4 mi-hgnn)
grf=(c2-1d c2-3d mi-hgnn-1d mi-hgnn-3d)
# The reference's sample-efficiency ratios (0.85 is the whole training part), for every model.
train_ratios=0.025,0.05,0.1,0.15,0.2125,0.425,0.6375,0.85
for step in "${steps[@]}"; do
    case $step in
    contact)
        for m in "${contact[@]}"; do
            timed "contact-$m" "$bin" sweep --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/sim-contact-$m" --seeds 0,5,42,3407
        done
        "$bin" report "${contact[@]/#/runs/sim-contact-}" --out runs/report-sim-contact
        ;;
    grf)
        for m in "${grf[@]}"; do
            timed "grf-$m" "$bin" sweep --config "configs/experiments/sim-grf-a1-$m.toml" \
                --out "runs/sim-grf-$m" --seeds 0,10,42,3407
        done
        "$bin" report "${grf[@]/#/runs/sim-grf-}" --out runs/report-sim-grf
        ;;
    ratios)
        for m in "${contact[@]}"; do
            timed "ratios-$m" "$bin" sweep --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/sim-ratios-$m" --seeds 3407 \
                --train-ratios "$train_ratios"
        done
        "$bin" report "${contact[@]/#/runs/sim-ratios-}" --out runs/report-sim-ratios
        ;;
    baselines)
        cnns=(cnn cnn-aug-c2 ecnn-c2)
        epochs=()
        [[ -n "${BASELINE_EPOCHS:-}" ]] && epochs=(--epochs "$BASELINE_EPOCHS")
        for m in "${cnns[@]}"; do
            timed "baselines-$m" "$bin" sweep --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/sim-contact-$m" --seeds "${BASELINE_SEEDS:-0,5,42,3407}" --backend flex \
                "${epochs[@]}"
        done
        "$bin" report "${contact[@]/#/runs/sim-contact-}" "${cnns[@]/#/runs/sim-contact-}" \
            --out runs/report-sim-contact-baselines
        ;;
    baseline-protocol)
        cnns=(cnn cnn-aug-c2 ecnn-c2)
        epochs=${PROTOCOL_EPOCHS:-60}
        patience=$((epochs / 5 > 10 ? epochs / 5 : 10))
        for m in "${cnns[@]}"; do
            timed "protocol-$m" "$bin" sweep --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/protocol-sim-contact-$m" --seeds 0,5,42,3407 \
                --epochs "$epochs" --patience "$patience"
        done
        for m in "${cnns[@]}"; do
            timed "protocol-ratios-$m" "$bin" sweep \
                --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/protocol-sim-ratios-$m" --seeds 3407 --train-ratios "$train_ratios" \
                --epochs "$epochs" --patience "$patience"
        done
        # The best validation epoch's weights, as the reference tests them.
        "$bin" report "${cnns[@]/#/runs/protocol-sim-contact-}" --weights best \
            --out runs/report-sim-contact-protocol
        "$bin" report "${cnns[@]/#/runs/protocol-sim-ratios-}" --weights best \
            --out runs/report-sim-ratios-protocol
        ;;
    baseline-ratios)
        # The baselines' sample-efficiency sweep (seed 3407, as the graph models' `ratios`).
        cnns=(cnn cnn-aug-c2 ecnn-c2)
        epochs=()
        [[ -n "${BASELINE_EPOCHS:-}" ]] && epochs=(--epochs "$BASELINE_EPOCHS")
        for m in "${cnns[@]}"; do
            timed "ratios-$m" "$bin" sweep \
                --config "configs/experiments/sim-contact-mini_cheetah-$m.toml" \
                --out "runs/sim-ratios-$m" --seeds 3407 --backend flex "${epochs[@]}" \
                --train-ratios "$train_ratios"
        done
        "$bin" report "${contact[@]/#/runs/sim-ratios-}" "${cnns[@]/#/runs/sim-ratios-}" \
            --out runs/report-sim-ratios-baselines
        ;;
    full)
        run=runs/sim-contact-full-k4
        config=configs/experiments/sim-contact-mini_cheetah-k4-full.toml
        if [[ -f $run/results.json ]]; then
            echo "full: $run has finished"
        elif [[ -f $run/manifest.json ]]; then
            timed full-k4-resumed "$bin" train --config "$config" --out "$run" --resume
        else
            timed full-k4 "$bin" train --config "$config" --out "$run"
        fi
        "$bin" report "$run" --out runs/report-sim-full
        ;;
    *)
        echo "sim-experiments: unknown step $step (contact grf ratios baselines baseline-ratios full)" >&2
        exit 2
        ;;
    esac
done
