#!/usr/bin/env bash
# `make demo`: runs the furthest stage of the pipeline that exists on the bundled song.
# When `think2sing animate` lands this becomes: animate data/demo/daisy.flac -> OUT/.
set -euo pipefail
bin=${1:?usage: demo.sh BINARY OUTDIR}
out=${2:?usage: demo.sh BINARY OUTDIR}
here=$(cd "$(dirname "$0")/.." && pwd)
song="$here/data/demo/daisy.flac"
lyrics="$here/data/demo/daisy.txt"
mkdir -p "$out"
"$bin" analyze "$song" --lyrics "$lyrics" -o "$out" --frames "$out/frames.csv"
echo "demo: wrote $(ls "$out" | tr '\n' ' ')into $out/" >&2
echo "demo: the sung lines with their acoustic descriptors:" >&2
cat "$out/lines.srt"
