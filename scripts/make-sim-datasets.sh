#!/usr/bin/env bash
# Simulated training and test sets for the contact (Mini-Cheetah) and GRF (A1) tasks, mirroring the
# real data sets' splits, then preprocessed into stores the sim-* experiment configs read:
#
#   OUTDIR/raw/mini_cheetah-contact/*.mat   one 1 kHz sequence per gait x terrain x command
#   OUTDIR/raw/a1-grf/*.mat                 one 500 Hz sequence per friction x speed x terrain
#   OUTDIR/mini_cheetah-contact-sim         store (mshgnn preprocess --format umich-contact)
#   OUTDIR/a1-grf-sim                       store (mshgnn preprocess --format quadsdk-grf)
#
# Mini-Cheetah: trained on trot, walk and bound on flat and rough ground, pace on flat only and
# pronk on rough only; tested on the held-out combinations pronk_flat and pace_rough and on a trot
# faster than any trained (trot_flat_fast). A1 (trot): trained on friction 0.6-1.0, speed 0.2-0.6
# m/s, flat ground; tested on unseen_friction (0.35), unseen_speed (0.9 m/s), unseen_terrain
# (rough) and unseen_all (all three). Every sequence has sensor noise (--noise) and its own seed.
#
# Usage: bash scripts/make-sim-datasets.sh [OUTDIR]   (default datasets/generated)
# Needs target/release/mshgnn (cargo build --release). Runs two simulations at a time; about
# 2-3 minutes on 2 cores (datasets/README.md has the measured sizes and time).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-datasets/generated}"
BIN="${MSHGNN:-target/release/mshgnn}"
JOBS="${JOBS:-2}"
if [[ ! -x "$BIN" ]]; then
  echo "make-sim-datasets: $BIN not found; run: cargo build --release" >&2
  exit 1
fi
start=$(date +%s)
MC="$OUT/raw/mini_cheetah-contact"
A1="$OUT/raw/a1-grf"
rm -rf "$MC" "$A1"
mkdir -p "$MC" "$A1"

# name robot gait terrain speed turn friction seconds seed
runs() {
  local s=20
  # Mini-Cheetah training: gaits x terrains, two commands each.
  local seed=100
  for gait in trot walk bound; do
    for terrain in flat rough; do
      echo "$MC/${gait}_${terrain}_a mini_cheetah $gait $terrain 0.4 0.0 0.8 $s $((seed++))"
      echo "$MC/${gait}_${terrain}_b mini_cheetah $gait $terrain 0.6 0.3 0.8 $s $((seed++))"
      echo "$MC/${gait}_${terrain}_c mini_cheetah $gait $terrain 0.2 -0.4 0.8 $s $((seed++))"
    done
  done
  echo "$MC/pace_flat_a mini_cheetah pace flat 0.4 0.0 0.8 $s $((seed++))"
  echo "$MC/pace_flat_b mini_cheetah pace flat 0.3 -0.3 0.8 $s $((seed++))"
  echo "$MC/pronk_rough_a mini_cheetah pronk rough 0.3 0.0 0.8 $s $((seed++))"
  echo "$MC/pronk_rough_b mini_cheetah pronk rough 0.2 0.3 0.8 $s $((seed++))"
  # Mini-Cheetah test: held-out gait x terrain combinations and speed.
  echo "$MC/pronk_flat mini_cheetah pronk flat 0.3 0.2 0.8 $s 201"
  echo "$MC/pace_rough mini_cheetah pace rough 0.4 -0.2 0.8 $s 202"
  echo "$MC/trot_flat_fast mini_cheetah trot flat 1.0 0.0 0.8 $s 203"
  # A1 training: trot, friction x speed x turn on flat ground.
  seed=300
  for mu in 0.6 0.8 1.0; do
    echo "$A1/train_mu${mu}_slow a1 trot flat 0.2 0.2 $mu $s $((seed++))"
    echo "$A1/train_mu${mu}_mid a1 trot flat 0.4 -0.3 $mu $s $((seed++))"
    echo "$A1/train_mu${mu}_fast a1 trot flat 0.6 0.0 $mu $s $((seed++))"
  done
  # A1 test: one held-out factor each, then all three.
  echo "$A1/unseen_friction a1 trot flat 0.4 0.0 0.35 $s 401"
  echo "$A1/unseen_speed a1 trot flat 0.9 0.0 0.8 $s 402"
  echo "$A1/unseen_terrain a1 trot rough 0.4 0.0 0.8 $s 403"
  echo "$A1/unseen_all a1 trot rough 0.9 0.0 0.35 $s 404"
}

one() {
  local out=$1 robot=$2 gait=$3 terrain=$4 speed=$5 turn=$6 mu=$7 secs=$8 seed=$9
  "$BIN" simulate --robot "$robot" --gait "$gait" --terrain "$terrain" --speed="$speed" \
    --turn="$turn" --friction "$mu" --seconds "$secs" --seed "$seed" --noise \
    --out "$out.mat" >"$out.json"
}
export -f one
export BIN
runs | xargs -P "$JOBS" -L 1 bash -c 'one "$@"' _

echo "sequence                     samples  falls  fallen_fraction  steps/s"
for j in "$MC"/*.json "$A1"/*.json; do
  python3 - "$j" 2>/dev/null <<'PY' || grep -o '"samples": [0-9]*' "$j"
import json, sys, os
d = json.load(open(sys.argv[1]))
name = os.path.basename(sys.argv[1])[:-5]
flag = "  <-- more than 5 % fallen" if d["fallen_fraction"] > 0.05 else ""
print(f"{name:28s} {d['samples']:8d} {d['falls']:6d} {d['fallen_fraction']:16.3f} {d['steps_per_second']:8.0f}{flag}")
PY
done
rm -f "$MC"/*.json "$A1"/*.json

"$BIN" preprocess --format umich-contact --input "$MC" --output "$OUT/mini_cheetah-contact-sim"
"$BIN" preprocess --format quadsdk-grf --input "$A1" --output "$OUT/a1-grf-sim"
end=$(date +%s)
echo
echo "raw:    $(du -sh "$MC" | cut -f1) mini_cheetah, $(du -sh "$A1" | cut -f1) a1"
echo "stores: $(du -sh "$OUT/mini_cheetah-contact-sim" | cut -f1) $OUT/mini_cheetah-contact-sim, $(du -sh "$OUT/a1-grf-sim" | cut -f1) $OUT/a1-grf-sim"
echo "time:   $((end - start)) s"
