#pragma once
// What the generator is given for one song, shared by `animate` and `eval`, so that eval scores the
// motion a user gets: how the song's audio is analysed (the input, a vocal stem or the vocal
// estimate, the lyrics and their language, the thresholds, the voice's own features for the jaw
// stage) and the generate options that analysis gives (its beats, the voice's features, the lyrics'
// timed phonemes for the articulation layer).
#include <filesystem>
#include <optional>
#include <string>

#include "think2sing/audio/analysis.h"
#include "think2sing/model/generator.h"
#include "think2sing/motion/articulation.h"

namespace t2s {

struct SongSource {
  std::filesystem::path audio;     // what the user gives (a mix, or a voice alone)
  std::filesystem::path vocals;    // optional: its isolated vocal stem
  bool separate_vocals = false;    // the model hears the vocal estimate of `audio`
  std::filesystem::path lyrics;    // optional: .lrc/.srt/.txt
  std::string language;            // the lyrics' ISO 639-1 code; empty = detected
};

// The analysis `animate` runs on a song for a generator with these options (the voice's features
// are estimated only when the jaw stage will use them).
AnalysisOptions song_analysis_options(const SongSource& song, const GenerateOptions& generate,
                                      const std::optional<DescriptorThresholds>& thresholds);

// The articulation layer's input from an analysis: its timed phonemes and its texted lines (a
// word-timed line is sung from its first word to its last word's end).
ArticulationInput articulation_input(const Analysis& analysis);

// `base` with the analysis' beats and voice features, and `articulation` when it is not null and
// has phonemes. The analysis and the articulation input must outlive the options.
GenerateOptions song_generate_options(const Analysis& analysis, const GenerateOptions& base,
                                      const ArticulationInput* articulation);

}  // namespace t2s
