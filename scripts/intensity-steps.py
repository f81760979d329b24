#!/usr/bin/env python3
"""Issue 39 item 4: the height step between *strongly* and *slightly*, per kind of brow and mouth motion.

  scripts/intensity-steps.py synthetic DATA_DIR EVAL_DIR [ROW]
      every GT subtitle of the evaluated clips (EVAL_DIR from `eval --rows gt --write-motion`) that asks
      slightly or strongly: the mean of its kind's ARKit channels over the subtitle's span, in the
      generated motion (EVAL_DIR/motion/CLIP/ROW.npz, ROW default "think2sing-gt-subtitles") and in the clip's
      captured motion (DATA_DIR/clips/CLIP/motion.npz, for reference)
  scripts/intensity-steps.py real BINARY WORK_DIR
      real recordings of the development set: one block of the voice (6 s; a brow raise 2 s), edited each way through
      `animate --subtitles` (seed 0); the block's mean of the same channels
Prints a markdown table (the step = strongly - slightly)."""
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

KINDS = {  # kind: (region, synonyms of the vocabulary, channels)
    # (the real-recording block: 6 s, but 2 s for a brow raise, whose subtitles in the corpus last
    # 1.1 s (median; p90 6.6 s) where the others' last about 6 s)
    "brow raise": ("eyebrows", ["raise", "lift", "arch"], ["browInnerUp", "browOuterUpLeft", "browOuterUpRight"]),
    "brow lower": ("eyebrows", ["lower", "furrow", "pull down"], ["browDownLeft", "browDownRight"]),
    "smile": ("mouth", ["smile", "smile with parted lips", "soft-smile", "smile with closed lips"], ["mouthSmileLeft", "mouthSmileRight"]),
    "frown": ("mouth", ["frown", "downturn mouth"], ["mouthFrownLeft", "mouthFrownRight"]),
}
STRONGLY = ["strongly", "sharply", "heavily", "significantly", "extremely"]
SLIGHTLY = ["slightly", "gently", "mildly", "faintly", "a little"]


def parse(text):
    """(kind, 'slightly'|'strongly') of one subtitle text "region: description", or None."""
    region, _, desc = text.partition(":")
    desc = desc.strip().lower().rstrip(".!")
    for kind, (reg, synonyms, _) in KINDS.items():
        if reg != region.strip():
            continue
        for s in sorted(synonyms, key=len, reverse=True):
            if desc.startswith(s + " "):
                adverb = desc[len(s) + 1:]
                if adverb in STRONGLY:
                    return kind, "strongly"
                if adverb in SLIGHTLY:
                    return kind, "slightly"
    return None


def srt_blocks(path):
    t = r"(\d+):(\d+):(\d+),(\d+)"
    for block in Path(path).read_text().strip().split("\n\n"):
        lines = block.strip().split("\n")
        m = re.match(t + r" --> " + t, lines[1])
        g = [int(x) for x in m.groups()]
        yield g[0] * 3600 + g[1] * 60 + g[2] + g[3] / 1000, g[4] * 3600 + g[5] * 60 + g[6] + g[7] / 1000, " ".join(lines[2:])


def channel_mean(npz, channels, a, b):
    m = np.load(npz)
    names = [str(x) for x in m["expression_names"]]
    fps = float(m["fps"])
    e = m["expression"][int(a * fps):max(int(b * fps), int(a * fps) + 1)]
    return float(np.mean([e[:, names.index(c)].mean() for c in channels]))


def table(rows):
    print("| kind | where | slightly (n) | strongly (n) | step |\n| --- | --- | --- | --- | --- |")
    for (kind, where), v in rows.items():
        s, g = v.get("slightly", []), v.get("strongly", [])
        if s and g:
            print(f"| {kind} | {where} | {np.mean(s):.3f} ({len(s)}) | {np.mean(g):.3f} ({len(g)}) | **{np.mean(g) - np.mean(s):+.3f}** |")


def synthetic(data, evaluated, row):
    rows = {}
    for clip_dir in sorted((Path(evaluated) / "motion").iterdir()):
        generated = clip_dir / f"{row}.npz"
        if not generated.exists():
            continue
        for a, b, text in srt_blocks(Path(data) / "clips" / clip_dir.name / "subtitles.srt"):
            asked = parse(text)
            if not asked:
                continue
            kind, word = asked
            channels = KINDS[kind][2]
            rows.setdefault((kind, "generated"), {}).setdefault(word, []).append(channel_mean(generated, channels, a, b))
            rows.setdefault((kind, "captured"), {}).setdefault(word, []).append(
                channel_mean(Path(data) / "clips" / clip_dir.name / "motion.npz", channels, a, b))
    table(dict(sorted(rows.items())))


def real(binary, work):
    root = Path(__file__).resolve().parent.parent / "tests" / "data" / "real"
    rows = {}
    for name in ["fishin_en_band", "vocadito01_vibeace_tl_band", "nitsong070_004_ja_acappella", "vocadito01_tl_acappella"]:
        meta = json.loads((root / f"{name}.json").read_text())
        start = next(s for s, e in meta["voiced"] if e - s >= 2.0) if name != "fishin_en_band" else 12.0
        for kind, (region, synonyms, channels) in KINDS.items():
            a = float(int(start + 0.999))
            b = a + (2 if kind == "brow raise" else 6)
            for word in ("slightly", "strongly"):
                out = Path(work) / name / f"{kind.replace(' ', '-')}-{word}"
                out.mkdir(parents=True, exist_ok=True)
                srt = out / "edit.srt"
                srt.write_text(f"1\n00:00:{int(a):02d},000 --> 00:00:{int(b):02d},000\n{region}: {synonyms[0]} {word}\n")
                subprocess.run([binary, "-q", "animate", str(root / f"{name}.flac"), "--subtitles", str(srt), "--seed", "0",
                                "--no-video", "-o", str(out / "run")], check=True)
                rows.setdefault((kind, f"{name} {a:.0f}-{b:.0f} s"), {})[word] = [channel_mean(out / "run" / "motion.npz", channels, a, b)]
    table(dict(sorted(rows.items())))


if __name__ == "__main__":
    if sys.argv[1] == "synthetic":
        synthetic(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else "think2sing-gt-subtitles")
    else:
        real(sys.argv[2], sys.argv[3])
