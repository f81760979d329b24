#!/usr/bin/env python3
# Usage: scripts/band-alignment.py BIN   (prints a markdown table; issue 38's figures)
# Issue 38 baseline on the band development set: plain-lyrics alignment (line-start MAE, share within
# 1 s, starts inside an annotated instrumental stretch) and voice-activity macro F of analysis.json's
# phrases against the annotated voiced stretches.
import json, os, subprocess, sys, tempfile
binp = sys.argv[1]
work = tempfile.mkdtemp(prefix='band-alignment-')
real = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'data', 'real')
names = [n[:-5] for n in sorted(os.listdir(real)) if n.endswith('_band.json')]
rows = []
for n in names:
    truth = json.load(open(f'{real}/{n}.json'))
    if not truth.get('lines'):
        continue
    out = os.path.join(work, n)
    os.makedirs(out, exist_ok=True)
    subprocess.run([binp, '-q', 'analyze', f'{real}/{n}.flac', '--lyrics', f'{real}/{n}.txt', '-o', out], check=True)
    a = json.load(open(f'{out}/analysis.json'))
    got = [l['start'] for l in a['lines']]
    want = [l['start'] for l in truth['lines']]
    k = min(len(got), len(want))
    err = [abs(got[i] - want[i]) for i in range(k)]
    inside = sum(1 for s in got if any(x[0] < s < x[1] for x in truth.get('instrumental', [])))
    fps = 100
    T = int(truth['excerpt_duration_s'] * fps) if 'excerpt_duration_s' in truth else int(a['duration_s'] * fps)
    def mask(spans):
        m = [False] * T
        for s in spans:
            a0, b0 = (s['start'], s['end']) if isinstance(s, dict) else (s[0], s[1])
            for t in range(max(0, int(a0 * fps)), min(T, int(b0 * fps))):
                m[t] = True
        return m
    v = mask(truth['voiced']); p = mask(a['phrases'])
    def f1(pos):
        tp = sum(1 for i in range(T) if v[i] == pos and p[i] == pos)
        fp = sum(1 for i in range(T) if v[i] != pos and p[i] == pos)
        fn = sum(1 for i in range(T) if v[i] == pos and p[i] != pos)
        return 2 * tp / max(1, 2 * tp + fp + fn)
    macro = (f1(True) + f1(False)) / 2
    rows.append((n, k, sum(err) / k, sum(e <= 1.0 for e in err) / k, inside, macro))
print('| recording | lines | line-start MAE s | within 1 s | starts in instrumental | voice macro F |')
print('| --- | --- | --- | --- | --- | --- |')
for r in rows:
    print(f'| {r[0]} | {r[1]} | {r[2]:.2f} | {100*r[3]:.0f} % | {r[4]} | {r[5]:.2f} |')
