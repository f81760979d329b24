#pragma once
// Vocal activity: sung phrases detected from voicing and energy on the 10 ms hop grid.
// A hop is active when it is voiced and louder than a gate set relative to the recording's
// loud level; active runs are joined across short gaps (unvoiced consonants) and extended
// over the loud unvoiced hops at their edges (initial and final consonants).
// Thread-safe (pure functions).
#include <vector>

#include "think2sing/audio/frame-features.h"

namespace t2s {

struct Phrase {
  double start = 0.0;  // seconds
  double end = 0.0;    // seconds
  double duration() const { return end - start; }
};

struct VocalActivityConfig {
  double gate_below_peak_db = 35.0;  // gate = loud level (95th percentile) minus this
  double absolute_floor_dbfs = -60.0;  // the gate is never below this
  double max_silent_gap_s = 0.16;    // gaps of silence this short are bridged (stop closures)
  double max_consonant_gap_s = 0.25; // gaps that stay above the gate are bridged up to this
  double max_edge_extension_s = 0.15;  // consonants before/after voicing joined to a phrase
  double min_phrase_s = 0.12;        // shorter runs are dropped
};

// The energy gate in dBFS for these hops (see VocalActivityConfig).
double vocal_gate_dbfs(const std::vector<HopFeature>& hops, const VocalActivityConfig& config = {});

// Phrases in time order; empty for silence or unpitched noise.
std::vector<Phrase> detect_phrases(const std::vector<HopFeature>& hops, const VocalActivityConfig& config = {});

// Joins consecutive phrases separated by less than `min_gap_s` (for untexted units).
std::vector<Phrase> merge_phrases(const std::vector<Phrase>& phrases, double min_gap_s);

// The parts of `phrases` inside `spans` (both in time order), shorter than min_s dropped.
std::vector<Phrase> intersect_phrases(const std::vector<Phrase>& phrases, const std::vector<Phrase>& spans,
                                      double min_s = 0.05);

// Seconds of phrase time inside [start, end).
double active_seconds(const std::vector<Phrase>& phrases, double start, double end);

}  // namespace t2s
