#pragma once
// Automatic timing of plain-text lyrics: each line is given a run of consecutive sung
// phrases (vocal activity) by dynamic programming, so that the phrases' sung time matches
// the line's syllable count at the song's mean singing rate and line breaks fall on the
// longest pauses. Phrases are merged into lines as needed; when there are fewer phrases
// than lines, the longest phrases are split first.
// Thread-safe (pure function).
#include <string>
#include <vector>

#include "think2sing/audio/vocal-activity.h"

namespace t2s {

struct AlignedLine {
  double start = 0.0;  // seconds
  double end = 0.0;
  std::string text;
  int syllables = 0;
  int first_phrase = -1;  // index range [first_phrase, last_phrase] into the phrases used
  int last_phrase = -1;
};

struct AlignmentConfig {
  double duration_sigma = 0.35;  // spread of ln(sung time / expected time) for one line
  double gap_cost_per_s = 10.0;  // cost of a pause of one second left inside a line
  double skip_cost = 4.0;        // cost of leaving a phrase without a line (noise, ad-lib)
  double skip_cost_per_s = 6.0;  // ... plus this per second of the phrase
  int max_phrases_per_line = 48;
};

// Assigns `lines` (text, in order) to `phrases` (in time order). Lines without syllables are
// dropped. Returns one AlignedLine per remaining line (all of them when phrases is non-empty,
// none when it is empty).
std::vector<AlignedLine> align_lyrics(const std::vector<std::string>& lines, std::vector<Phrase> phrases,
                                      const AlignmentConfig& config = {});

}  // namespace t2s
