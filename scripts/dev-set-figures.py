#!/usr/bin/env python3
"""The real-song figures of issue 19 on the development set (tests/data/real/): each recording is
animated (`think2sing animate --no-video`, seed 0, its lyrics when known) and the jaw opening
(motion.npz jaw_pose, first axis, radians) is compared with the hand-checked stretches of NAME.json:

  band recordings:        jaw std inside the voiced stretches / std inside the instrumental ones (target >= 2),
                          and the mean opening sung / instrumental (reported beside it, no target)
  a-cappella recordings:  Pearson r of the opening with the voiced indicator (>= 0.5), and the mean
                          opening in voiced frames / in the silent gaps (>= 2)
  all recordings pooled:  the neck's p99 of |angle| per axis (motion.npz neck_pose, degrees), the measure of
                          `dataset stats` (issue 18: within 20 % of the training corpus's, never beyond 25)

  scripts/dev-set-figures.py BINARY WORK_DIR [ANIMATE_ARGS...]   e.g. --separate-vocals, --model M
Prints a markdown table on stdout."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

binary, work = sys.argv[1], Path(sys.argv[2])
extra = sys.argv[3:]
real = Path(__file__).resolve().parent.parent / "tests" / "data" / "real"
work.mkdir(parents=True, exist_ok=True)


def inside(t, stretches):
    return np.array([any(a <= x < b for a, b in stretches) for x in t])


print("| recording | accompaniment | figure | value | target |\n| --- | --- | --- | --- | --- |")
necks = []
for meta_path in sorted(real.glob("*.json")):
    name = meta_path.stem
    meta = json.loads(meta_path.read_text())
    out = work / name
    args = [binary, "-q", "--threads", "1", "animate", str(real / f"{name}.flac"), "--seed", "0", "--no-video", "-o", str(out)]
    lyrics = real / f"{name}.txt"
    if lyrics.exists() and lyrics.read_text().strip():
        args += ["--lyrics", str(lyrics)]
    subprocess.run(args + extra, check=True)
    m = np.load(out / "motion.npz")
    necks.append(np.degrees(np.abs(m["neck_pose"].reshape(-1, 3).astype(np.float64))))
    jaw = np.abs(m["jaw_pose"][:, 0].astype(np.float64))
    t = np.arange(len(jaw)) / float(m["fps"])
    voiced = inside(t, meta["voiced"])
    if meta["accompaniment"] == "band":
        instrumental = inside(t, meta["instrumental"])
        ratio = jaw[voiced].std() / max(jaw[instrumental].std(), 1e-9)
        print(f"| {name} | band | jaw std sung / instrumental | {ratio:.2f} | >= 2 |")
        opening = jaw[voiced].mean() / max(jaw[instrumental].mean(), 1e-9)
        print(f"| {name} | band | jaw opening sung / instrumental (mean; not a target) | {opening:.2f} | - |")
    else:
        gaps = inside(t, meta["silence"])
        r = np.corrcoef(jaw, voiced.astype(np.float64))[0, 1]
        ratio = jaw[voiced].mean() / max(jaw[gaps].mean(), 1e-9) if gaps.any() else float("nan")
        print(f"| {name} | a-cappella | jaw-voicing r | {r:.2f} | >= 0.5 |")
        print(f"| {name} | a-cappella | jaw opening voiced / gaps | {ratio:.2f} | >= 2 |")
neck = np.concatenate(necks)
p99 = np.percentile(neck, 99, axis=0)
print(f"| all {len(necks)} pooled | - | neck p99 pitch / yaw / roll (max), degrees | "
      f"{p99[0]:.1f} / {p99[1]:.1f} / {p99[2]:.1f} ({neck.max():.1f}) | corpus's +20 %, <= 25 |")
