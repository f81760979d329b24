#!/usr/bin/env bash
# docs/lips/contact-sheet.png: one real sung line (nitsong070_007 of the development set, its
# word-timed LRC) rendered at the labelled /a/, /i/, /u/, /m/ and /o/ (times from its .phones).
# Usage: scripts/lip-contact-sheet.sh BIN [OUT.png]   (AUDIO_MOUTH=1: without the articulation layer, for comparison;
# REAL=tests/data/real/NAME and SHOTS="t:phone ..." for another recording, e.g. the band mix:
# REAL=tests/data/real/nitsong070_004_vibeace_ja_band SHOTS="5.69:a 10.38:i 21.12:u 10.19:m 5.99:m 1.33:o")
set -euo pipefail
bin="$1"; out="${2:-docs/lips/contact-sheet.png}"
real=${REAL:-tests/data/real/nitsong070_007_ja_acappella}
shots=${SHOTS:-"1.10:a 2.30:i 22.10:u 10.93:m 6.50:o"}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$bin" -q animate "$real.flac" --lyrics "$real.lrc" ${AUDIO_MOUTH:+--audio-mouth} --no-video -o "$work/run"
"$bin" -q render "$work/run/motion.npz" -o "$work/line.mp4" --size 384
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
inputs=()
i=0
for shot in $shots; do
  t=${shot%%:*}; p=${shot##*:}; i=$((i + 1))
  ffmpeg -loglevel error -y -ss "$t" -i "$work/line.mp4" -frames:v 1 \
    -vf "drawtext=text='/$p/ ${t}s':fontcolor=white:fontsize=20:x=10:y=10:fontfile=$font" "$work/$i.png"
  inputs+=(-i "$work/$i.png")
done
ffmpeg -loglevel error -y "${inputs[@]}" -filter_complex "hstack=inputs=$(( ${#inputs[@]} / 2 ))" "$out"
echo "wrote $out"
