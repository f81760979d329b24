#pragma once
// Music beats and tempo from the onset-strength envelope (10 ms hops): tempo by the
// autocorrelation of the envelope under a log-normal prior around 120 BPM (a lag that does not
// divide the groove's repetition into whole beats is taken for a syncopation, and the lag is re-read
// at four and eight beats; estimate_tempo), then beats by dynamic programming that trades onset strength against
// deviation from that tempo (Ellis, "Beat tracking by dynamic programming", JNMR 2007).
// aubio 0.4.9's causal tempo tracker was tried first and dropped: on the synthetic click
// tracks of tests/audio/beat-tracker-test.cpp it needs ~2.5 s to lock and then skips beats
// (F = 0.28-0.92 at 90-140 BPM over its window/hop settings).
//
// Thread-safe (pure functions).
#include <filesystem>
#include <vector>

#include "think2sing/core/progress.h"

namespace t2s {

struct Beats {
  std::vector<double> times;  // seconds, increasing
  double tempo_bpm = 0.0;     // 0 when fewer than 4 beats were found
};

struct BeatTrackerConfig {
  double prior_bpm = 120.0;     // centre of the tempo prior
  double prior_octaves = 1.0;   // its standard deviation, in octaves
  double min_bpm = 40.0;
  double max_bpm = 240.0;
  // Weight of (ln of interval / period)^2 in the beat DP. 400: at Ellis' 100 the path wandered
  // between the sixteenths of a syncopated groove even at the right tempo (a drummer's funk groove,
  // tests/data/real/gmd_drummer1_funk-groove1_138.mid through FluidR3, in a numpy port of this
  // tracker: F 0.30 at 100, 0.93 at 400).
  double tightness = 400.0;
  double min_periodicity = 0.1; // envelope autocorrelation at the tempo needed to report beats
};

// Tempo (BPM) that best explains the envelope's periodicity; 0 for a flat envelope or one
// without a steady pulse (noise: autocorrelation under config.min_periodicity).
double estimate_tempo(const std::vector<float>& onset, double hop_s, const BeatTrackerConfig& config = {});

// Beats of an onset envelope sampled every `hop_s` seconds. No beats without a steady pulse.
Beats track_beats(const std::vector<float>& onset, double hop_s, const BeatTrackerConfig& config = {});

// Tempo from beat times: 60 / mean of the inter-beat intervals within 15% of their median
// (gaps and slips excluded); 0 for fewer than 4 beats.
double tempo_from_beats(const std::vector<double>& times);

// Decodes `path` (any format, see AudioDecoder) and tracks its beats (for --accompaniment).
Beats track_beats_file(const std::filesystem::path& path, const Progress& progress = {});

// Beat-tracking F-measure (MIREX): an estimate within `tolerance` seconds of an unmatched
// reference beat is a hit; F = 2PR / (P + R). 1 when both are empty, 0 when one is.
double beat_f_measure(const std::vector<double>& estimated, const std::vector<double>& reference,
                      double tolerance = 0.07);

}  // namespace t2s
