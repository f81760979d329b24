#!/usr/bin/env bash
# `make demo`: animates the bundled song with the embedded default model: analysis, motion
# subtitles (AGRA + offline Sing-CoT), motion.npz, head.glb, livelink.csv, preview.mp4, run.json.
set -euo pipefail
bin=${1:?usage: demo.sh BINARY OUTDIR}
out=${2:?usage: demo.sh BINARY OUTDIR}
here=$(cd "$(dirname "$0")/.." && pwd)
song="$here/data/demo/daisy.flac"
lyrics="$here/data/demo/daisy.txt"
"$bin" animate "$song" --lyrics "$lyrics" -o "$out"
echo "demo: wrote $(ls "$out" | tr '\n' ' ')into $out/" >&2
echo "demo: the motion subtitles it reasoned (edit them and rerun with --subtitles to regenerate):" >&2
head -n 24 "$out/subtitles.srt"
echo "demo: open $out/preview.mp4 to watch, $out/head.glb in any glTF viewer" >&2
