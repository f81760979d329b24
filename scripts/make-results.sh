#!/usr/bin/env bash
# Regenerates docs/RESULTS.md: the paper's tables for the embedded default model on the held-out
# split of its own training corpus (the same synthetic corpus `make model` trains on; rebuilt here
# when WORK_DIR lacks it): `think2sing eval --baselines all --oracle` (comparison, ablation and Intensity2Motion oracle rows) and
# `think2sing index eval` (AGRA / lyrics-only RAG / no retrieval), then checks the paper's orderings.
#
#   scripts/make-results.sh BINARY [WORK_DIR] [OUTPUT.md]      (the Makefile's `make results`)
set -euo pipefail
bin="${1:?usage: make-results.sh BINARY [WORK_DIR] [OUTPUT.md]}"
work="${2:-model-work}"
out="${3:-docs/RESULTS.md}"
root="$(cd "$(dirname "$0")/.." && pwd)"
models="$root/models"
songs="${SONGS:-330}"
seeds="${SEEDS:-0 1 2 3 4}"
sweep="${SWEEP-1 1.5 2 3 4}"  # SWEEP="" leaves the guidance sweep out
clips="${CLIPS:-30}"  # held-out songs evaluated (of 47); 30 keeps the whole run near 30 min here

start=$(date +%s)
mkdir -p "$work"
if [ ! -f "$work/corpus/corpus.done" ]; then
  "$bin" synth --songs "$songs" --seed 2026 --lyric-disjoint -o "$work/corpus"
  touch "$work/corpus/corpus.done"
fi
[ -f "$work/data/index.sqlite" ] || "$bin" dataset build "$work/corpus" -o "$work/data" --features-from mix
eval_start=$(date +%s)
"$bin" eval "$work/data" --baselines all --oracle --max-clips "$clips" --write-motion -o "$work/results" > /dev/null
eval_seconds=$(( $(date +%s) - eval_start ))
# mean ± sd over sampling seeds, and the guidance sweep (adherence against FID_fm and Freeze), GT subtitles only
# shellcheck disable=SC2086
"$bin" eval "$work/data" --rows gt --seeds $seeds --max-clips "$clips" -o "$work/results/seeds" > /dev/null
for w in $sweep; do
  "$bin" eval "$work/data" --rows gt --guidance "$w" --max-clips "$clips" -o "$work/results/guidance-$w" > /dev/null
done
"$bin" index eval "$work/data" --index "$models/think2sing-small.agra.sqlite" -o "$work/results/retrieval.md" > /dev/null
/usr/bin/python3 "$root/scripts/results-markdown.py" "$work/results" "$eval_seconds" \
  "synth --songs $songs --seed 2026 --lyric-disjoint; eval --max-clips $clips" > "$out.tmp"
{
  echo
  echo "## The voice in a full mix (issue 38: \`scripts/band-alignment.py\` on tests/data/real, docs/VOICE.md)"
  echo
  echo "With the shipped singing-voice detector:"
  echo
  /usr/bin/python3 "$root/scripts/band-alignment.py" "$bin"
  echo
  echo "Without it (\`--voice-detector none\`: voicing and energy alone):"
  echo
  /usr/bin/python3 "$root/scripts/band-alignment.py" "$bin" --voice-detector none
  echo
  echo "## Intensity words: the height step (issue 39: \`scripts/intensity-steps.py\`)"
  echo
  echo "The mean of each kind's ARKit channels over the span of every GT subtitle that asks *slightly* or *strongly*"
  echo "(brow raise: browInnerUp + browOuterUp; lower: browDown; smile: mouthSmile; frown: mouthFrown), in the"
  echo "generated motion (Think2Sing, GT subtitles, seed 0) and the captured one:"
  echo
  /usr/bin/python3 "$root/scripts/intensity-steps.py" synthetic "$work/data" "$work/results"
  echo
  echo "Real recordings: one block of the voice (6 s; a brow raise 2 s, the corpus's raises last 1.1 s) edited each"
  echo "way through \`animate --subtitles\` (seed 0):"
  echo
  /usr/bin/python3 "$root/scripts/intensity-steps.py" real "$bin" "$work/intensity-steps"
} >> "$out.tmp"
mv "$out.tmp" "$out"
echo "make-results: wrote $out in $(( $(date +%s) - start )) s" >&2
