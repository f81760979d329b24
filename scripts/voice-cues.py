#!/usr/bin/env python3
"""Frame cues that might tell the voice from the band, measured on the band recordings of the
development set (tests/data/real/, issue 19), and what a jaw gate built on one of them would do.

For each band recording, through the mix and through `--separate-vocals`:
  1. `think2sing analyze` (features.t2sf, 30 fps) and the AUC of each cue for "annotated voiced
     stretch" against "annotated instrumental stretch" (1 = separates them, 0.5 = chance):
       loudness      frame loudness (dBFS)
       voicing       pitch confidence
       pitch_moving  share of frames within +-0.25 s whose pitch moves by 0.03-1 semitone from the
                     previous frame (a voice's vibrato and glides; an instrument's notes are level)
       mel_flux      change of the 300-3500 Hz spectral envelope shape between frames, over 0.3 s
  2. `think2sing animate --free-jaw` and the jaw stage of motion/jaw-voicing.h redone here, with
     and without a gate that scales the jaw by pitch_moving / 0.5 (clipped to 1; 30 ms rise,
     120 ms fall): the issue's figure (jaw std sung / instrumental, target >= 2) for both.
On the a-cappella recordings, the same jaw without and with the gate: jaw-voicing r and the mean
opening voiced / in the gaps (the issue's other jaw figures).
With --synthetic DIR (a `think2sing synth` output), also each song's mean gate inside and outside
its sung notes, from its clean vocal and from its mix, and, animating the mix (`--free-jaw`), the
jaw's Pearson r with the song's GT jaw and its mean absolute error (rad) without and with the gate.

  scripts/voice-cues.py BINARY WORK_DIR [--synthetic DIR]
Prints markdown tables on stdout."""
import json
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np

binary, work = sys.argv[1], Path(sys.argv[2])
synthetic = Path(sys.argv[sys.argv.index("--synthetic") + 1]) if "--synthetic" in sys.argv else None
real = Path(__file__).resolve().parent.parent / "tests" / "data" / "real"
work.mkdir(parents=True, exist_ok=True)
MEAN_OPENING = 0.081  # the shipped model's motion_mean of the jaw's first axis (docs/MODEL.md)


def read_features(path):
    raw = path.read_bytes()
    _, _, header, fps, frames, mel, columns, _ = struct.unpack("<4sIIfIIII", raw[:32])
    a = np.frombuffer(raw[header:], dtype="<f4").reshape(frames, columns).astype(np.float64)
    return {"fps": fps, "mel": a[:, :mel], "f0": a[:, mel], "voicing": a[:, mel + 1], "loud": a[:, mel + 2]}


def inside(t, stretches):
    m = np.zeros(len(t), bool)
    for a, b in stretches:
        m |= (t >= a) & (t < b)
    return m


def auc(score, pos, neg):
    a, b = score[pos], score[neg]
    ranks = np.concatenate([a, b]).argsort().argsort() + 1.0
    return (ranks[: len(a)].sum() - len(a) * (len(a) + 1) / 2) / (len(a) * len(b))


def box(x, frames):
    return np.convolve(x, np.ones(frames) / frames, "same")


def follow(x, fps, rise=0.03, fall=0.12):
    """The jaw stage's envelope follower, forwards then backwards."""
    up, down = np.exp(-1 / (rise * fps)), np.exp(-1 / (fall * fps))

    def once(y):
        s, out = y[0], np.empty_like(y)
        for i, v in enumerate(y):
            k = up if v > s else down
            s = k * s + (1 - k) * v
            out[i] = s
        return out

    return once(once(x)[::-1])[::-1]


def pitch_moving(f):
    st = np.where(f["f0"] > 0, 12 * np.log2(np.maximum(f["f0"], 1.0) / 440.0), np.nan)
    step = np.abs(np.diff(st, prepend=np.nan))
    moving = ((step > 0.03) & (step < 1.0)).astype(np.float64)
    return box(moving, 15)


def cues(f):
    shape = f["mel"] - f["mel"].mean(1, keepdims=True)
    flux = np.sqrt((np.diff(shape, axis=0, prepend=shape[:1]) ** 2)[:, 10:55].mean(1))
    return {"loudness": f["loud"], "voicing": f["voicing"], "pitch_moving": pitch_moving(f), "mel_flux": box(flux, 9)}


def gate(f):
    return np.clip(follow(np.clip(pitch_moving(f) / 0.5, 0, 1), f["fps"]), 0, 1)


def jaw_stage(f, jaw, g=None):
    levels = f["loud"][f["loud"] > -90]
    threshold = np.percentile(levels, 95) - 25
    loud = (f["loud"] >= threshold).astype(np.float64)
    sung = np.where((f["loud"] >= threshold) & (f["f0"] > 0), np.clip(f["voicing"], 0, 1), 0.0)
    loud = np.clip(follow(loud, f["fps"]) * 1.3, 0, 1)
    sung = np.clip(follow(sung, f["fps"]) * 1.3, 0, 1)
    if g is not None:
        loud, sung = loud * g, sung * g
    return loud * np.maximum(jaw, sung * 0.5 * MEAN_OPENING)


def run(args):
    subprocess.run([binary, "-q", "--threads", "1"] + [str(a) for a in args], check=True)


def recording(name, extra):
    """Analyses and animates (free jaw) one development-set recording; its features and jaw, frame-aligned."""
    tag = "sep" if extra else "mix"
    audio, lyrics = real / f"{name}.flac", real / f"{name}.txt"
    lyric_args = ["--lyrics", lyrics] if lyrics.exists() and lyrics.read_text().strip() else []
    run(["analyze", audio, *lyric_args, *extra, "-o", work / f"{name}.{tag}.analysis"])
    run(["animate", audio, *lyric_args, *extra, "--seed", "0", "--no-video", "--free-jaw", "-o", work / f"{name}.{tag}.free"])
    f = read_features(work / f"{name}.{tag}.analysis" / "features.t2sf")
    jaw = np.load(work / f"{name}.{tag}.free" / "motion.npz")["jaw_pose"][:, 0].astype(np.float64)
    n = min(len(jaw), len(f["f0"]))
    return {k: (v[:n] if isinstance(v, np.ndarray) else v) for k, v in f.items()}, jaw[:n], np.arange(n) / f["fps"]


FRONT_ENDS = (("mix", []), ("--separate-vocals", ["--separate-vocals"]))
names = ["loudness", "voicing", "pitch_moving", "mel_flux"]
print("| recording | front end | " + " | ".join(f"AUC {n}" for n in names) +
      " | std ratio, jaw stage | std ratio, stage + gate |\n|" + " --- |" * (len(names) + 4))
for meta_path in sorted(real.glob("*_band.json")):
    name, meta = meta_path.stem, json.loads(meta_path.read_text())
    for front, extra in FRONT_ENDS:
        f, jaw, t = recording(name, extra)
        sung, instrumental = inside(t, meta["voiced"]), inside(t, meta["instrumental"])
        c = cues(f)

        def ratio(j):
            j = np.abs(j)
            return j[sung].std() / max(j[instrumental].std(), 1e-9)

        print(f"| {name} | {front} | " + " | ".join(f"{auc(c[k], sung, instrumental):.2f}" for k in names) +
              f" | {ratio(jaw_stage(f, jaw)):.2f} | {ratio(jaw_stage(f, jaw, gate(f))):.2f} |")

print("\n| a-cappella recording | front end | jaw-voicing r, stage | stage + gate | voiced / gap opening, stage | stage + gate |"
      "\n| --- | --- | --- | --- | --- | --- |")
for meta_path in sorted(real.glob("*_acappella.json")):
    name, meta = meta_path.stem, json.loads(meta_path.read_text())
    for front, extra in FRONT_ENDS:
        f, jaw, t = recording(name, extra)
        voiced, gaps = inside(t, meta["voiced"]), inside(t, meta["silence"])
        rs, ratios = [], []
        for g in (None, gate(f)):
            j = np.abs(jaw_stage(f, jaw, g))
            rs.append(f"{np.corrcoef(j, voiced.astype(np.float64))[0, 1]:.2f}")
            ratios.append(f"{j[voiced].mean() / max(j[gaps].mean(), 1e-9):.1f}")
        print(f"| {name} | {front} | {rs[0]} | {rs[1]} | {ratios[0]} | {ratios[1]} |")

if synthetic:
    print("\n| synthetic song | style | mean gate in notes / outside, clean vocal | mix | jaw vs GT r / error, stage"
          " | stage + gate |\n| --- | --- | --- | --- | --- | --- |")
    for song in sorted(p for p in synthetic.iterdir() if (p / "meta.json").exists()):
        meta = json.loads((song / "meta.json").read_text())
        row = []
        for source in ("vocal", "mix"):
            out = work / f"{song.name}.{source}.analysis"
            run(["analyze", song / f"{source}.wav", "-o", out])
            f = read_features(out / "features.t2sf")
            t = np.arange(len(f["f0"])) / f["fps"]
            notes = inside(t, [(a, b) for a, b, *_ in meta["notes"]])
            g = gate(f)
            row.append(f"{g[notes].mean():.2f} / {g[~notes].mean():.2f}")
        run(["animate", song / "mix.wav", "--seed", "0", "--no-video", "--free-jaw", "-o", work / f"{song.name}.free"])
        jaw = np.load(work / f"{song.name}.free" / "motion.npz")["jaw_pose"][:, 0].astype(np.float64)
        truth = np.abs(np.load(song / "motion.npz")["jaw_pose"][:, 0].astype(np.float64))
        n = min(len(jaw), len(f["f0"]), len(truth))
        f = {k: (v[:n] if isinstance(v, np.ndarray) else v) for k, v in f.items()}  # the mix's features
        for g in (None, gate(f)):
            j = np.abs(jaw_stage(f, jaw[:n], g))
            row.append(f"{np.corrcoef(j, truth[:n])[0, 1]:.2f} / {np.abs(j - truth[:n]).mean():.3f}")
        print(f"| {song.name} | {meta['band'].get('style')} | " + " | ".join(row) + " |")
