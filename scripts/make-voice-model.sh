#!/usr/bin/env bash
# Retrains the shipped singing-voice detector (models/think2sing-voice.npz) from scratch: the
# synthetic corpus of `make model` (made here when absent) plus the real voices and instrumentals of
# data/voice-detector/ (SOURCES.md there) and two annotated a-cappella voices of tests/data/real.
#
#   scripts/make-voice-model.sh BINARY [WORK_DIR]      (the Makefile's `make voice-model`)
#
# Override the size with SONGS=… (corpus songs read), CLIPS=…, STEPS=…. About 15 minutes on the
# project's 2-core machine (docs/VOICE.md); two libtorch threads, so two runs differ in the last digits.
set -euo pipefail
bin="${1:?usage: make-voice-model.sh BINARY [WORK_DIR]}"
work="${2:-model-work}"
songs="${SONGS:-200}"
clips="${CLIPS:-4000}"
steps="${STEPS:-6000}"
root="$(cd "$(dirname "$0")/.." && pwd)"
data="$root/data/voice-detector"
real="$root/tests/data/real"

mkdir -p "$work"
if [ ! -f "$work/corpus/corpus.done" ]; then
  "$bin" synth --songs 330 --seed 2026 --lyric-disjoint -o "$work/corpus"
  touch "$work/corpus/corpus.done"
fi
args=()
sf2=/usr/share/sounds/sf2/FluidR3_GM.sf2  # fluid-soundfont-gm: sampled instruments for the pieces
[ -f "$sf2" ] && args+=(--soundfont-bands 300 --soundfont "$sf2")
for f in "$data"/voices/*.flac; do args+=(--stem "$f"); done
for f in "$data"/instrumentals/*.flac; do args+=(--instrumental "$f"); done
"$bin" train-voice --corpus "$work/corpus" --corpus-songs "$songs" --clips "$clips" --steps "$steps" --batch-size 32 \
  --voice "$real/vocadito10_en_acappella.flac" --voice "$real/vocadito14_en_acappella.flac" "${args[@]}" \
  -o "$root/models/think2sing-voice.npz"
