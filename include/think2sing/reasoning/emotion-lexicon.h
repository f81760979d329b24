#pragma once
// The offline Lyrics2Emo step (Sing-CoT step 1 without an LLM): a lyric emotion lexicon of
// valence/arousal per English word (written for think2sing, in [-1, 1] and [0, 1]) with negation
// handling, combined with the acoustic arousal of the line's volume/pitch/rate levels.
// Thread-safe (the lexicon is an immutable static table).
#include <optional>
#include <string_view>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/lyrics/emotion.h"

namespace t2s {

struct Affect {
  double valence = 0.0;  // -1 (negative) .. 1 (positive)
  double arousal = 0.0;  // 0 (calm) .. 1 (excited)
  int hits = 0;          // lexicon words found (0 = the text carries no affect)
};

// Valence/arousal of one word (lowercase, simple plural/-ed/-ing forms folded); nullopt when unknown.
std::optional<Affect> lexicon_affect(std::string_view word);
std::size_t lexicon_size();

// Mean affect of a lyric line. A negator ("not", "never", "no", "n't", "without", ...) flips and
// damps the valence of the next affective word within three words ("not happy" is negative).
Affect lyric_affect(std::string_view text);

// Acoustic arousal in [0, 1] from the levels (high volume, pitch and rate raise it); 0.5 when unknown.
double acoustic_arousal(const AcousticDescriptors& d);

// Combines lyric affect with acoustic arousal and maps (valence, arousal) to an emotion label:
// positive + aroused = joyful, positive + calm = tender, mildly positive = hopeful, negative +
// aroused = angry, negative + calm = sad, otherwise neutral.
Emotion classify_affect(const Affect& lyric, double acoustic_arousal, Affect* combined = nullptr);

}  // namespace t2s
