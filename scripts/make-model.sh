#!/usr/bin/env bash
# Retrains the embedded default model (models/think2sing-small.t2s + its AGRA index and
# thresholds) from scratch: synthetic corpus -> dataset -> AGRA index -> train -> inference file.
# Deterministic: fixed seeds and one libtorch thread, so the same code gives the same model.
#
#   scripts/make-model.sh BINARY [WORK_DIR]      (the Makefile's `make model`)
#
# Override the size with SONGS=…, STEPS=…, BASELINE_STEPS=… (default: STEPS), BATCH=…, LR_SCHEDULE=constant|cosine, LIP_WEIGHT=… (docs/MODEL.md records what was shipped); BASELINES="regression
# direct-flame lyrics-sub" also trains those variants on the same split (models/think2sing-small-VARIANT.t2s).
set -euo pipefail
bin="${1:?usage: make-model.sh BINARY [WORK_DIR]}"
work="${2:-model-work}"
songs="${SONGS:-330}"
steps="${STEPS:-2500}"  # the shipped model (docs/MODEL.md); more steps resume from its checkpoint
baseline_steps="${BASELINE_STEPS:-$steps}"  # the baselines: the full model's recipe (issue 39: a fair table)
batch="${BATCH:-32}"
schedule="${LR_SCHEDULE:-cosine}"  # the shipped model and its baselines: 4e-4 down to 4e-5 (docs/MODEL.md)
lip_weight="${LIP_WEIGHT:-1}"  # the lips through the head model (train --lip-weight; used by the variants that predict intensities)
root="$(cd "$(dirname "$0")/.." && pwd)"
models="$root/models"
mkdir -p "$models"

start=$(date +%s)
mkdir -p "$work"
if [ ! -f "$work/corpus/corpus.done" ]; then
  "$bin" synth --songs "$songs" --seed 2026 --lyric-disjoint -o "$work/corpus"
  touch "$work/corpus/corpus.done"
fi
"$bin" dataset build "$work/corpus" -o "$work/data" --features-from mix
# the index is kept once built (delete it, or the work folder, after changing the corpus)
[ -f "$work/data/agra.sqlite" ] || "$bin" index build "$work/data"
resume=()
[ -f "$work/run/checkpoint.t2s" ] && resume=(--resume)
"$bin" --threads 1 train "$work/data" -o "$work/run" --preset small --variant full \
  --train-steps "$steps" --batch-size "$batch" --seed 2026 --checkpoint-every 250 --eval-windows 64 \
  --lr-schedule "$schedule" --lr-final 0.1 --lip-weight "$lip_weight" --release "$models/think2sing-small.t2s" "${resume[@]}"
cp "$work/data/agra.sqlite" "$models/think2sing-small.agra.sqlite.tmp"
mv "$models/think2sing-small.agra.sqlite.tmp" "$models/think2sing-small.agra.sqlite"
cp "$work/data/thresholds.json" "$models/think2sing-small.thresholds.json.tmp"
mv "$models/think2sing-small.thresholds.json.tmp" "$models/think2sing-small.thresholds.json"
# the held-out curve and the adaptive weights (every --log-every steps), not every step
grep -E '"heldout_x0"|"weights"' "$work/run/metrics.jsonl" > "$models/think2sing-small.metrics.jsonl"
# Baselines on the same split and settings (`eval --baselines all`), e.g. BASELINES="regression direct-flame lyrics-sub".
for variant in ${BASELINES:-}; do
  resume=()
  [ -f "$work/run-$variant/checkpoint.t2s" ] && resume=(--resume)
  "$bin" --threads 1 train "$work/data" -o "$work/run-$variant" --preset small --variant "$variant" \
    --train-steps "$baseline_steps" --batch-size "$batch" --seed 2026 --checkpoint-every 250 --eval-windows 64 \
    --lr-schedule "$schedule" --lr-final 0.1 --lip-weight "$lip_weight" --release "$models/think2sing-small-$variant.t2s" "${resume[@]}"
done
echo "make-model: done in $(( $(date +%s) - start )) s" >&2
