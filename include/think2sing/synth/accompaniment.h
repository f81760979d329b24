#pragma once
// A generated accompaniment for a score: drums on the beat (kick on strong beats, snare on the
// back beats, hi-hats on every half beat), a bass on chord roots and sustained chords, following a
// diatonic progression in the score's key. Gives beat tracking and the beat-alignment metric real
// music to work on.
#include <random>
#include <vector>

#include "think2sing/synth/score.h"

namespace t2s {

// Mono audio at `sample_rate`, `timing.duration` seconds long, peak about 0.5.
std::vector<float> render_accompaniment(const Score& score, const ScoreTiming& timing, int sample_rate, std::mt19937_64& rng);

// vocal + accompaniment, the accompaniment `accompaniment_db` below the vocal's RMS; the result is
// normalised to a peak of 0.9. The shorter input is zero-padded.
std::vector<float> mix_tracks(const std::vector<float>& vocal, const std::vector<float>& accompaniment, double accompaniment_db);

}  // namespace t2s
