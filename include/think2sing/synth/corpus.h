#pragma once
// `think2sing synth`: the Festival-sung synthetic corpus. One folder per clip (= song):
//   vocal.wav   the vocal stem (16 kHz mono)        mix.wav     vocal + accompaniment
//   lyrics.lrc  exact line and word times            score.xml   the Festival score
//   motion.npz  ground-truth motion, t2s-head-v1     meta.json   song, singer, tempo, emotions
// Deterministic for a given seed: the same seed gives byte-identical motion.npz and lyrics.lrc.
// A clip folder appears complete or not at all (written under a temporary name, then renamed);
// re-running skips finished clips.
#include <cstdint>
#include <filesystem>

#include "think2sing/core/progress.h"

namespace t2s {

struct CorpusOptions {
  int songs = 12;
  int singers = 8;
  std::uint64_t seed = 0;
  int threads = 2;
  // Lyric-disjoint split: every 10th song (by its seed; the first song when no song of a corpus of two
  // or more is one) is a test song and sings only the lines of the bank's held-out fifth
  // (held_out_line), every other song only the rest; meta.json records the split, which `dataset build`
  // keeps. Off: every song draws from the whole bank, the builder splits by song. `think2sing synth`
  // turns it on unless --lyric-overlap is given.
  bool lyric_disjoint = false;
  int min_lines = 14, max_lines = 20;  // lines per song (each 2-5 s sung, plus rests)
  std::filesystem::path output;
};

struct CorpusSummary {
  int written = 0;
  int skipped = 0;  // already present
  double seconds_of_audio = 0.0;
};

CorpusSummary synthesize_corpus(const CorpusOptions& options, const Progress& progress = {});

// The clip folder name of song `index`: "song-0007".
std::string clip_name(int index);

}  // namespace t2s
