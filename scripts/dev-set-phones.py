#!/usr/bin/env python3
"""Phone labels and word-timed LRC of the development set's nitech recordings.

From the HTS full-context labels that the recordings' source ships (nnsvs/nnsvs tests/data,
CC BY 3.0, the same licence as the audio), writes for each excerpt
  tests/data/real/NAME.phones  "start end phone" in seconds from the excerpt's start
  tests/data/real/NAME.lrc     the excerpt's lines with a word time for each word (enhanced LRC):
                               a word starts at its first mora's first phone (hiragana morae
                               matched to the labels' morae in order)
Usage: scripts/dev-set-phones.py NNSVS_CHECKOUT
"""
import json
import pathlib
import sys

REAL = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "real"
SOURCES = {
    "nitsong070_004_ja_acappella": "tests/data/nitech_jp_song070_f001_004.lab",
    "nitsong070_007_ja_acappella": "tests/data/label_phone_align/nitech_jp_song070_f001_007.lab",
}
VOWELS = set("aiueoAIUEO")
SMALL = set("ゃゅょぁぃぅぇぉャュョァィゥェォ")
SILENT = {"pau", "sil", "br"}


def read_lab(path, offset):
    phones = []
    for line in open(path, encoding="utf-8"):
        f = line.split()
        if len(f) < 3:
            continue
        label = f[2]
        if "-" in label and "+" in label:
            label = label[label.index("-") + 1:label.index("+")]
        phones.append((int(f[0]) * 1e-7 - offset, int(f[1]) * 1e-7 - offset, label))
    return phones


def morae(word):
    return sum(1 for ch in word if ch not in SMALL)


def lrc_time(t):
    t = max(0.0, t)
    m, s = divmod(t, 60)
    return f"{int(m):02d}:{s:05.2f}"


def main():
    root = pathlib.Path(sys.argv[1])
    for name, lab in SOURCES.items():
        meta = json.loads((REAL / f"{name}.json").read_text(encoding="utf-8"))
        offset, length = meta["excerpt_start_s"], meta["excerpt_duration_s"]
        phones = [p for p in read_lab(root / lab, offset) if p[1] > 0 and p[0] < length]
        with open(REAL / f"{name}.phones", "w", encoding="utf-8") as out:
            out.write(f"# phones of {name}: from {lab} (nnsvs/nnsvs, CC BY 3.0), minus {offset} s\n")
            for s, e, p in phones:
                out.write(f"{max(0.0, s):.4f} {min(length, e):.4f} {p}\n")
        lines = []
        for line in meta["lines"]:
            inside = [p for p in phones if p[2] not in SILENT and p[0] >= line["start"] - 0.3 and p[1] <= line["end"] + 0.3]
            # morae of the labels: a mora ends at a vowel, N or cl
            mora_starts, repeats, current, previous = [], [], None, None
            for s, e, p in inside:
                if current is None:
                    current = s
                if p in VOWELS or p in ("N", "cl"):
                    # a vowel right after the same vowel: the sung long vowel of one mora ("sorootte")
                    if p in VOWELS and previous == p and current == s:
                        repeats.append(len(mora_starts))
                    mora_starts.append(current)
                    current = None
                previous = p
            words = line["text"].split()
            need = sum(morae(w) for w in words)
            for k in reversed(repeats):
                if len(mora_starts) > need:
                    del mora_starts[k]
            if need != len(mora_starts):
                sys.exit(f"{name}: line '{line['text']}' has {need} morae, the labels {len(mora_starts)}")
            tags, k = [], 0
            for w in words:
                tags.append(f"<{lrc_time(mora_starts[k])}>{w}")
                k += morae(w)
            lines.append(f"[{lrc_time(line['start'])}]" + " ".join(tags) + f" <{lrc_time(line['end'])}>")
        (REAL / f"{name}.lrc").write_text("\n".join(lines) + "\n", encoding="utf-8")
        print(f"{name}: {len(phones)} phones, {len(lines)} word-timed lines")


if __name__ == "__main__":
    main()
