#include "think2sing/pipeline/song-inputs.h"

#include <algorithm>

namespace t2s {

AnalysisOptions song_analysis_options(const SongSource& song, const GenerateOptions& generate,
                                      const std::optional<DescriptorThresholds>& thresholds) {
  AnalysisOptions o;
  o.lyrics = song.lyrics;
  o.language = song.language;
  o.vocals = song.vocals;
  o.separate_vocals = song.separate_vocals;
  o.voice_features = generate.jaw_follows_voice;  // the jaw stage's live-voice gate
  o.thresholds = thresholds;
  return o;
}

ArticulationInput articulation_input(const Analysis& analysis) {
  ArticulationInput in;
  in.phones = analysis.phonemes;
  for (const auto& l : analysis.lines) {
    if (l.text.empty()) continue;
    // a word-timed line is sung from its first word's time to its last word's end (an LRC line
    // lasts until the next one starts, rests included)
    const double end = !l.words.empty() && l.words.back().end > l.start ? std::min(l.end, l.words.back().end) : l.end;
    in.lines.emplace_back(l.start, end);
  }
  return in;
}

GenerateOptions song_generate_options(const Analysis& analysis, const GenerateOptions& base,
                                      const ArticulationInput* articulation) {
  GenerateOptions g = base;
  g.beats = analysis.beats.times;
  g.voice = analysis.voice_frames();
  g.voice_spans = analysis.accompanied && !analysis.voice_detector.empty() ? &analysis.voice_activity : nullptr;
  g.articulation = articulation && !articulation->phones.empty() ? articulation : nullptr;
  return g;
}

}  // namespace t2s
