#pragma once
// Generated song scores: key, scale, tempo, meter, melody contour with phrase arcs, rests and held
// notes, one note per syllable of lyric lines drawn from the lyric bank. A score knows its own
// timing exactly (the ground truth of the corpus) and writes Festival's singing XML.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "think2sing/lyrics/emotion.h"
#include "think2sing/lyrics/phoneme-timing.h"
#include "think2sing/lyrics/timed-lyrics.h"
#include "think2sing/synth/festival.h"

namespace t2s {

struct ScoreSyllable {
  int midi = 60;
  double beats = 1.0;
  std::vector<std::string> phones;  // from Festival's lexicon
  bool stressed = false;
};

struct ScoreWord {
  std::string text;
  std::vector<ScoreSyllable> syllables;
};

struct ScoreLine {
  std::string text;
  Emotion emotion = Emotion::kNeutral;
  std::vector<ScoreWord> words;
  double rest_after = 1.0;  // beats
};

struct Score {
  std::string id;
  double bpm = 100.0;        // real tempo (beats per minute)
  int beats_per_bar = 4;
  int tonic_midi = 57;       // key
  bool minor = false;
  double lead_in = 4.0;      // beats of accompaniment before the first line
  double tail = 4.0;         // beats after the last line
  std::vector<ScoreLine> lines;

  double beat_seconds() const { return 60.0 / bpm; }
};

// Exact timing of a score, seconds from the start of the audio.
struct TimedNote {
  double start = 0.0, end = 0.0;
  int midi = 60;
  int line = 0, word = 0, syllable = 0;  // indices into the score
};
struct ScoreTiming {
  std::vector<TimedNote> notes;
  std::vector<double> beat_times;  // every beat of the accompaniment, from 0
  double duration = 0.0;           // including lead-in and tail
};
ScoreTiming score_timing(const Score& score);

// The score's lyrics with exact line and word times (LRC, enhanced word tags).
TimedLyrics score_lyrics(const Score& score);

// The phones Festival sings, on the score's exact notes (lyrics/phoneme-timing.h's layout of a
// syllable on its note; ARPAbet phones as IPA with their visemes): the corpus' phone ground truth.
std::vector<TimedPhone> score_phones(const Score& score, const ScoreTiming& timing);

// Festival singing-mode XML that sings exactly `score_timing(score)`.
std::string festival_score_xml(const Score& score);

struct ScoreStyle {
  double bpm_min = 60.0, bpm_max = 160.0;
  int transpose = 0;  // the singer's range, semitones added to the key
};

// Composes a score for `lines` (text + emotion), with pronunciations from Festival's lexicon.
// Deterministic for a given rng state.
Score compose_score(const std::string& id, const std::vector<std::pair<std::string, Emotion>>& lines,
                    const std::map<std::string, Pronunciation>& lexicon, const ScoreStyle& style, std::mt19937_64& rng);

// The MIDI note of scale degree `degree` (0 = the tonic; negative and >= 7 cross octaves) of the
// score's key and mode, counted from `base_midi` (the tonic in the wanted octave).
int scale_degree_midi(const Score& score, int base_midi, int degree);

// Lowercase words of a lyric line (letters and apostrophes), as looked up in the lexicon.
std::vector<std::string> lyric_words(const std::string& line);

}  // namespace t2s
