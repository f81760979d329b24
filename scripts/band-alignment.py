#!/usr/bin/env python3
# Usage: scripts/band-alignment.py BIN [--voice-detector FILE|none]   (prints a markdown table)
# Issue 38's figures on the development set (tests/data/real): plain-lyrics alignment (line-start
# MAE, share within 1 s, starts inside an annotated instrumental stretch) where a recording has
# lyrics, and the voice/no-voice macro F against the annotated voiced stretches of analysis.json's
# voice_activity (the detector; '-' without one) and of its phrases (vocal activity).
import json, os, subprocess, sys, tempfile
binp = sys.argv[1]
extra = sys.argv[2:]
work = tempfile.mkdtemp(prefix='band-alignment-')
real = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'data', 'real')
names = [n[:-5] for n in sorted(os.listdir(real)) if n.endswith('.json') and not n.startswith('.')]
names = [n for n in names if n.endswith('_band')] + [n for n in names if not n.endswith('_band')]
fps = 100


def mask(spans, T):
    m = [False] * T
    for s in spans:
        a0, b0 = (s['start'], s['end']) if isinstance(s, dict) else (s[0], s[1])
        for t in range(max(0, int(a0 * fps)), min(T, int(b0 * fps))):
            m[t] = True
    return m


def macro_f(v, p):
    def f1(pos):
        tp = sum(1 for i in range(len(v)) if v[i] == pos and p[i] == pos)
        fp = sum(1 for i in range(len(v)) if v[i] != pos and p[i] == pos)
        fn = sum(1 for i in range(len(v)) if v[i] == pos and p[i] != pos)
        return 2 * tp / max(1, 2 * tp + fp + fn)
    return (f1(True) + f1(False)) / 2


print('| recording | lines | line-start MAE s | within 1 s | starts in instrumental | voice macro F (detector) | voice macro F (phrases) |')
print('| --- | --- | --- | --- | --- | --- | --- |')
for n in names:
    truth = json.load(open(f'{real}/{n}.json'))
    if 'voiced' not in truth:
        continue
    out = os.path.join(work, n)
    os.makedirs(out, exist_ok=True)
    lyrics = ['--lyrics', f'{real}/{n}.txt'] if truth.get('lines') else []
    subprocess.run([binp, '-q', 'analyze', f'{real}/{n}.flac', *lyrics, '-o', out, *extra], check=True)
    a = json.load(open(f'{out}/analysis.json'))
    T = int(a['duration_s'] * fps)
    v = mask(truth['voiced'], T)
    det = '-' if a.get('voice_activity') is None else f"{macro_f(v, mask(a['voice_activity'], T)):.2f}"
    phr = f"{macro_f(v, mask(a['phrases'], T)):.2f}"
    if truth.get('lines'):
        got = [l['start'] for l in a['lines']]
        want = [l['start'] for l in truth['lines']]
        k = min(len(got), len(want))
        err = [abs(got[i] - want[i]) for i in range(k)]
        # inside an instrumental stretch, beyond the 0.2 s a consonant may start before the voice
        inside = sum(1 for s in got if any(x[0] <= s < x[1] - 0.2 for x in truth.get('instrumental', [])))
        mae = f'{sum(err) / k:.2f}' if k else '-'
        within = f'{100 * sum(e <= 1.0 for e in err) / k:.0f} %' if k else '-'
        print(f'| {n} | {len(got)}/{len(want)} | {mae} | {within} | {inside} | {det} | {phr} |')
    else:
        untexted = [l for l in a['lines'] if any(x[0] <= l['start'] < x[1] - 0.2 for x in truth.get('instrumental', []))]
        print(f'| {n} | untexted {len(a["lines"])} | - | - | {len(untexted)} | {det} | {phr} |')
