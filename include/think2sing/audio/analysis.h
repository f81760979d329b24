#pragma once
// The whole `think2sing analyze` pipeline (paper §AGRA, the query side): a recording and
// optional lyrics in; subtitle units sub_s = (τ_start, τ_end, [lyric_s, D_s]) with the acoustic
// description D_s, music beats and tempo, the silence rate, and the frame features out.
//
// Lyric timing, in order of preference: a timed LRC/SRT file is trusted; a plain-text file is
// aligned to the detected phrases, weighted by singing evidence (lyric-alignment.h); without
// lyrics, an ASR endpoint if configured; otherwise the phrases become untexted units.
//
// Thread-safe: analyze_audio keeps no shared state (several may run at once).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/asr-client.h"
#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/beat-tracker.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/vocal-activity.h"
#include "think2sing/core/progress.h"
#include "think2sing/lyrics/phoneme-timing.h"

namespace t2s {

struct AnalysisOptions {
  double fps = kDefaultMotionFps;              // motion frame rate of the frame features
  std::filesystem::path lyrics;                // .lrc/.srt (trusted) or .txt (aligned); empty: none
  std::string language;                        // the lyrics' ISO 639-1 code for their phonemes; empty: detected
  std::filesystem::path accompaniment;         // beats from this file instead of the input
  // The voice: an isolated vocal stem feeds everything but the beats (it must last as long as
  // the input to within kStemDurationToleranceS); or, with separate_vocals, a vocal estimate of
  // the input (vocal-separation.h). Not yet the default: on white noise the estimate's comb
  // makes a pitch the tracker calls sung (Analysis.NoiseGivesNoSungLinesAndNoCrash fails).
  std::filesystem::path vocals;
  bool separate_vocals = false;
  // When the features come from the mix (neither of the above): also estimate the voice's own
  // features (vocal separation, in the same decode) into Analysis::voice, for the jaw stage's
  // live-voice gate (motion/jaw-voicing.h). About 4x the cost of the analysis alone.
  bool voice_features = false;
  // The singing-voice detector (voice-detector.h): a detector file; empty: the shipped one when
  // installed (find_voice_detector()); "none": the hand-made cues alone (vocal activity).
  std::string voice_detector;
  std::optional<AsrConfig> asr;                // used when no lyrics are given
  std::optional<DescriptorThresholds> thresholds;  // global thresholds; default: this singer's lines
  double untexted_gap_s = 0.35;                // untexted units: phrases closer than this are joined
};

// One subtitle unit.
struct AnalyzedLine {
  double start = 0.0;  // seconds
  double end = 0.0;
  std::string text;    // empty for an untexted unit
  int syllables = 0;   // 0 when untexted
  AcousticDescriptors descriptors;
  // In [0, 1]: how well an aligned line's syllables fit its stretch of singing (align_lyrics);
  // 1 for trusted timing (LRC/SRT, ASR) and untexted units.
  double confidence = 1.0;
  std::vector<LyricWord> words = {};  // word times, when the lyrics had them (enhanced LRC, word-level SRT)
};

struct Analysis {
  std::string source_path;
  AudioInfo source;                  // of the input file
  double duration = 0.0;             // seconds (of the decoded signal)
  std::string lyrics_source = "none";  // "lrc", "srt", "aligned", "asr", "none"
  std::vector<AnalyzedLine> lines;
  // The lyrics' phonemes, timed (lyrics/phoneme-timing.h), in `language` (ISO 639-1, detected
  // unless given); words the G2P could not read are in unknown_words (and warned about).
  std::string language;
  std::vector<TimedPhone> phonemes;
  std::vector<std::string> unknown_words;
  DescriptorThresholds thresholds;
  Beats beats;
  std::string beats_source = "mix";  // "mix" or "accompaniment"
  std::string vocals_source = "separated";  // "separated", "stem" or "mix" (the input as it is)
  std::string vocals_path;                  // the stem, when vocals_source is "stem"
  double silence_rate = 0.0;         // non-vocal segments / all segments (see analysis_json)
  std::vector<Phrase> phrases;       // detected vocal activity (inside voice_activity, with a detector)
  // The singing-voice detector's view: per 10 ms hop the probability that a voice sings, and the
  // spans where it does; both empty without a detector (voice_detector names the file used).
  std::vector<float> voice_probability;
  std::vector<Phrase> voice_activity;
  std::string voice_detector;
  // A band plays (singing_evidence's accompaniment >= 0.5): then the phrases are kept inside
  // voice_activity, and the jaw stage (motion/jaw-voicing.h) shuts the jaw before its first span
  // and after its last.
  bool accompanied = false;
  std::vector<HopFeature> hops;      // 10 ms detector outputs
  FrameFeatures frames;              // at options.fps
  // The vocal estimate's features when `frames` are the mix's and voice_features was asked for;
  // empty otherwise. voice_frames() gives whichever features are the voice's, or null.
  FrameFeatures voice;
  const FrameFeatures* voice_frames() const {
    if (vocals_source != "mix") return &frames;
    return voice.frames() > 0 ? &voice : nullptr;
  }
};

// A vocal stem may differ from the mix by this much (seconds; it is cut or padded with silence
// to the mix's length, with a warning past 0.1 s); more is refused: not a stem of this mix.
inline constexpr double kStemDurationToleranceS = 2.0;

// Runs the pipeline. Throws InputError for unreadable audio/lyrics/stem, UserError for bad options,
// a stem whose length does not match, or ASR failures. Silence or noise gives a valid analysis with no lines.
Analysis analyze_audio(const std::filesystem::path& audio, const AnalysisOptions& options = {},
                       const Progress& progress = {});

// Silence rate (paper's dataset section: non-vocal / total segments). The segments are the
// units plus every gap of at least kMinSilentSegmentS around them (an instrumental break, not
// a breath); a segment is non-vocal when less than 10 % of it is vocal activity.
// 1 for a recording with no vocal activity, 0 for an empty one.
inline constexpr double kMinSilentSegmentS = 2.0;
double silence_rate(const std::vector<AnalyzedLine>& lines, const std::vector<Phrase>& phrases, double duration);

// analysis.json (schema in docs/FORMATS.md).
nlohmann::json analysis_json(const Analysis& analysis);
// lines.srt: one block per unit, text `lyric  [volume=high pitch=moderate rate=low]`.
std::string lines_srt(const Analysis& analysis);
// The bracketed description of one unit, e.g. "[volume=high pitch=moderate rate=low]"
// (a descriptor without a value is left out).
std::string describe_levels(const AcousticDescriptors& d);

// Writes analysis.json, lines.srt and features.t2sf into `out_dir` (created if needed), and
// the frame CSV to `frames_csv` when it is non-empty. Every file is written atomically.
void write_analysis(const Analysis& analysis, const std::filesystem::path& out_dir,
                    const std::filesystem::path& frames_csv = {});

}  // namespace t2s
