#!/usr/bin/env python3
"""The lip figures of issue 36 on the development set's phone-labelled recordings (tests/data/real/NAME.phones):
each is animated (`think2sing animate --no-video`, seed 0) with its word-timed LRC, its plain lyrics and, as the
baseline, plain lyrics with --audio-mouth; then

  think2sing lips      bilabial closure, rounded/spread, open/close, aperture r (docs/METRICS.md)
  word onsets          share of words beginning with m/b/p whose aperture (JawOpen - mouthClose) reaches
                       <= 25 % of the vowel-peak median within the word's first phone +- 30 ms
  JawOpen peak         median over sung words of each word's largest JawOpen
  dips / boundary      aperture dips of >= 0.1 (a local minimum 0.1 under the maxima on both sides before the
                       next minimum) per syllable (mora) boundary inside the annotated lines
  one value            the largest share of sung frames holding one JawOpen value (3 decimals)
  std in / out         jaw std inside the annotated lines / outside them

  scripts/dev-set-lips.py BINARY WORK_DIR
Prints a markdown table on stdout."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

binary, work = sys.argv[1], Path(sys.argv[2])
real = Path(__file__).resolve().parent.parent / "tests" / "data" / "real"
work.mkdir(parents=True, exist_ok=True)
VOWELS = set("aiueoAIUEO")
NUCLEI = VOWELS | {"N", "cl"}
SILENT = {"pau", "sil", "br"}
BILABIAL = {"m", "b", "p", "my", "by", "py"}


def phones(name):
    out = []
    for line in (real / f"{name}.phones").read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        s, e, p = line.split()[:3]
        out.append((float(s), float(e), p))
    return out


def figures(motion, labels, meta):
    z = np.load(motion)
    fps = float(z["fps"])
    names = list(z["expression_names"])
    jaw = np.clip(z["jaw_pose"][:, 0] / 0.35, 0, 1)
    close = np.clip(z["expression"][:, names.index("mouthClose")], 0, 1)
    ap = jaw - close
    t = np.arange(len(jaw)) / fps
    frames = lambda a, b: np.where((t >= a) & (t <= b))[0]
    peaks = [ap[frames(s, e)].max() for s, e, p in labels if p in VOWELS and len(frames(s, e))]
    ref = float(np.median(peaks))
    inl = np.zeros(len(t), bool)
    for line in meta["lines"]:
        inl |= (t >= line["start"]) & (t <= line["end"])
    # words: from the LRC's word times (their first phone is the label starting there)
    words = []
    for line in (real / f"{motion.parent.name.split('@')[0]}.lrc").read_text().splitlines():
        parts = line.split("<")[1:]
        times = [float(p[:2]) * 60 + float(p[3:8]) for p in parts]
        for a, b in zip(times, times[1:]):
            words.append((a, b))
    onset_closed = onset_n = 0
    word_peaks = []
    for a, b in words:
        first = min((l for l in labels if l[0] >= a - 0.02 and l[2] not in SILENT), key=lambda l: l[0], default=None)
        ks = frames(a, b)
        if len(ks):
            word_peaks.append(jaw[ks].max())
        if first and first[2] in BILABIAL:
            onset_n += 1
            k = frames(first[0] - 0.03, first[1] + 0.03)
            onset_closed += bool(len(k)) and ap[k].min() <= 0.25 * ref
    # dips of >= 0.1 inside the lines, per mora boundary inside the lines
    x = ap[inl]
    dips, lo, hi, falling = 0, x[0] if len(x) else 0, x[0] if len(x) else 0, False
    for v in x:
        if not falling:
            hi = max(hi, v)
            if v <= hi - 0.1:
                falling, lo = True, v
        else:
            lo = min(lo, v)
            if v >= lo + 0.1:
                dips += 1
                falling, hi = False, v
    nuclei = [s for s, e, p in labels if p in NUCLEI and inl[min(len(t) - 1, int(round(s * fps)))]]
    boundaries = 0
    for line in meta["lines"]:
        n = sum(1 for s in nuclei if line["start"] - 0.2 <= s <= line["end"])
        boundaries += max(0, n - 1)
    sung = np.round(jaw[inl], 3)
    one = np.unique(sung, return_counts=True)[1].max() / max(1, len(sung))
    return {
        "word_onsets": f"{onset_closed}/{onset_n}",
        "jaw_peak": float(np.median(word_peaks)) if word_peaks else 0.0,
        "dips": dips / max(1, boundaries),
        "one_value": float(one),
        "std_ratio": float(jaw[inl].std() / max(1e-6, jaw[~inl].std())),
    }


print("| recording | lyrics | closure | rounded/spread | open/close | r | m/b/p word onsets | JawOpen word peak | dips/boundary | one value | std in/out |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for labels_path in sorted(real.glob("*.phones")):
    name = labels_path.stem
    meta = json.loads((real / f"{name}.json").read_text())
    labels = phones(name)
    for mode, lyrics, extra in (("word-timed", f"{name}.lrc", []), ("plain", f"{name}.txt", []),
                                ("audio only", f"{name}.txt", ["--audio-mouth"])):
        out = work / f"{name}@{mode.replace(' ', '-')}"
        subprocess.run([binary, "-q", "--threads", "1", "animate", str(real / f"{name}.flac"), "--lyrics", str(real / lyrics),
                        "--seed", "0", "--no-video", *extra, "-o", str(out)], check=True)
        subprocess.run([binary, "-q", "lips", str(out / "motion.npz"), "--phones", str(labels_path), "--json",
                        str(out / "lips.json")], check=True, stdout=subprocess.DEVNULL)
        m = json.loads((out / "lips.json").read_text())
        f = figures(out / "motion.npz", labels, meta)
        print(f"| {name} | {mode} | {m['bilabials_closed']}/{m['bilabials']} | {m['rounded_spread']:.2f} | {m['open_close']:.2f} | "
              f"{m['aperture_r']:.3f} | {f['word_onsets']} | {f['jaw_peak']:.2f} | {f['dips']:.2f} | {f['one_value']:.3f} | "
              f"{f['std_ratio']:.1f} |")
