#include "think2sing/audio/analysis.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "think2sing/audio/feature-extractor.h"
#include "think2sing/audio/pitch-tracker.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/audio/voice-detector.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/srt.h"
#include "think2sing/lyrics/lyric-alignment.h"
#include "think2sing/lyrics/singing-evidence.h"
#include "think2sing/lyrics/syllables.h"
#include "think2sing/lyrics/timed-lyrics.h"
#include "think2sing/reasoning/lyric-language.h"

namespace t2s {
namespace {

constexpr std::int64_t kProgressSteps = 1000;
// Phrase bridging for lyric alignment (see VocalActivityConfig for the coarse defaults).
constexpr double kFineSilentGapS = 0.04;
constexpr double kFineConsonantGapS = 0.08;

// Aligned lines below this confidence are named in a warning.
constexpr double kLowConfidence = 0.3;

// The detector `spec` names (voice_detector option), with its file in `used`; nullopt for "none"
// or when none is installed.
std::optional<VoiceDetector> load_detector(const std::string& spec, std::string& used) {
  if (spec == "none") return std::nullopt;
  std::optional<std::filesystem::path> path = spec.empty() ? find_voice_detector() : std::filesystem::path(spec);
  if (!path) return std::nullopt;
  used = path->string();
  return VoiceDetector::load(*path);
}

void warn_low_confidence(const std::vector<AnalyzedLine>& lines, const std::filesystem::path& audio) {
  std::vector<std::string> low;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].confidence < kLowConfidence) low.push_back(std::to_string(i + 1));
  if (low.empty()) return;
  log_warn("{} of {} lyric lines of '{}' were placed with low confidence (line{} {}): their times may be wrong; give "
           "timed lyrics (LRC) or the vocal stem (--vocals) to be sure",
           low.size(), lines.size(), audio.string(), low.size() > 1 ? "s" : "", fmt::join(low, ", "));
}

// The end of the vocal activity that starts at or after `start` (untexted-unit rule).
double activity_end_after(const std::vector<Phrase>& units, double start, double fallback) {
  for (const auto& u : units) {
    if (u.end > start + 0.05) return u.end;
  }
  return fallback;
}

std::vector<AnalyzedLine> lines_from_timed(const TimedLyrics& lyrics, const std::vector<Phrase>& units,
                                           double duration) {
  std::vector<AnalyzedLine> lines;
  for (const auto& l : lyrics.lines) {
    if (l.start >= duration) continue;
    AnalyzedLine a;
    a.start = l.start;
    a.end = l.end >= 0.0 ? l.end : activity_end_after(units, l.start, std::min(duration, l.start + 5.0));
    a.end = std::clamp(a.end, a.start, duration);
    a.text = l.text;
    a.syllables = count_syllables(l.text);
    a.words = l.words;
    lines.push_back(std::move(a));
  }
  return lines;
}

// The lines' phonemes (lyrics/phoneme-timing.h), on the analysed voice's hops; a warning names the
// words the G2P cannot read.
void time_lyric_phonemes(Analysis& a, const std::string& language) {
  std::vector<LyricLine> texted;
  std::vector<int> index;  // of each texted line among the analysis' lines
  std::string all_text;
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    const AnalyzedLine& l = a.lines[i];
    if (l.text.empty()) continue;
    texted.push_back({l.start, l.end, l.text, l.words});
    index.push_back(static_cast<int>(i));
    all_text += l.text + "\n";
  }
  if (texted.empty()) return;
  a.language = !language.empty() ? language : std::string(language_code(detect_language(all_text)));
  PhonemeTrack track = time_phonemes(texted, a.language, a.hops);
  for (auto& p : track.phones) p.line = index[static_cast<std::size_t>(p.line)];
  a.phonemes = std::move(track.phones);
  a.unknown_words = std::move(track.unknown_words);
  if (!a.unknown_words.empty()) {
    std::string list;
    for (std::size_t i = 0; i < a.unknown_words.size() && i < 8; ++i) list += (i ? ", '" : "'") + a.unknown_words[i] + "'";
    if (a.unknown_words.size() > 8) list += fmt::format(" and {} more", a.unknown_words.size() - 8);
    log_warn("no phonemes for {} in language '{}' (espeak-ng cannot read {}): their mouth follows the audio", list,
             a.language, a.unknown_words.size() == 1 ? "it" : "them");
  }
}

}  // namespace

std::string describe_levels(const AcousticDescriptors& d) {
  std::vector<std::string> parts;
  if (d.volume) parts.push_back(fmt::format("volume={}", level_name(*d.volume)));
  if (d.pitch) parts.push_back(fmt::format("pitch={}", level_name(*d.pitch)));
  if (d.rate) parts.push_back(fmt::format("rate={}", level_name(*d.rate)));
  std::string out = "[";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? " " : "") + parts[i];
  return out + "]";
}

double silence_rate(const std::vector<AnalyzedLine>& lines, const std::vector<Phrase>& phrases, double duration) {
  if (duration <= 0.0) return 0.0;
  std::vector<Phrase> segments;
  double cursor = 0.0;
  for (const auto& l : lines) {
    if (l.start - cursor >= kMinSilentSegmentS) segments.push_back({cursor, l.start});
    segments.push_back({l.start, l.end});
    cursor = std::max(cursor, l.end);
  }
  if (duration - cursor >= kMinSilentSegmentS || segments.empty()) segments.push_back({cursor, duration});
  int silent = 0;
  for (const auto& s : segments) {
    if (active_seconds(phrases, s.start, s.end) < 0.1 * s.duration()) ++silent;
  }
  return static_cast<double>(silent) / static_cast<double>(segments.size());
}

Analysis analyze_audio(const std::filesystem::path& audio, const AnalysisOptions& options, const Progress& progress) {
  Analysis a;
  a.source_path = audio.string();
  // Lyrics first: a bad lyrics file fails before minutes of audio work.
  std::optional<TimedLyrics> lyrics;
  if (!options.lyrics.empty()) lyrics = load_lyrics(options.lyrics);

  AudioDecoder decoder(audio);
  a.source = decoder.info();
  std::unique_ptr<AudioDecoder> stem;
  if (!options.vocals.empty()) {
    stem = std::make_unique<AudioDecoder>(options.vocals);
    const double mix_s = decoder.info().duration(), stem_s = stem->info().duration();
    if (std::abs(mix_s - stem_s) > kStemDurationToleranceS) {
      throw UserError(fmt::format("vocal stem '{}' lasts {:.1f} s but '{}' {:.1f} s: a stem must come from the same "
                                  "mix, from its start (at most {:.0f} s apart)",
                                  options.vocals.string(), stem_s, audio.string(), mix_s, kStemDurationToleranceS));
    }
    if (std::abs(mix_s - stem_s) > 0.1) {
      log_warn("vocal stem '{}' lasts {:.2f} s, the mix {:.2f} s: the stem is cut or padded with silence to the mix",
               options.vocals.string(), stem_s, mix_s);
    }
  }
  FeatureExtractor features(options.fps);
  const std::optional<VoiceDetector> detector = load_detector(options.voice_detector, a.voice_detector);
  if (detector) features.keep_hop_mel();
  const bool own_beats = options.accompaniment.empty();
  // The band's onsets for the beats, when the features come from the voice alone.
  FeatureExtractor mix_features(options.fps, PitchConfig{}, /*with_pitch=*/false);
  const std::int64_t front_span = own_beats ? 950 : 800;
  const Progress front = progress.slice(0, front_span, kProgressSteps);
  if (stem) {
    extract_features(decoder, mix_features, front.slice(0, 300, 1000), "mix");
    extract_stem_features(*stem, mix_features.samples_seen(), features, front.slice(300, 700, 1000), "vocal stem");
    a.vocals_source = "stem";
    a.vocals_path = options.vocals.string();
  } else if (options.separate_vocals) {
    extract_separated_features(decoder, features, own_beats ? &mix_features : nullptr, front, "vocal separation");
  } else if (options.voice_features) {
    // the model hears the mix; the jaw stage also gets the voice's estimate (one decode for both)
    FeatureExtractor voice(options.fps);
    extract_separated_features(decoder, voice, &features, front, "audio features and vocal estimate");
    a.voice = voice.take_frames();
    a.vocals_source = "mix";
  } else {
    extract_features(decoder, features, front, "audio features");
    a.vocals_source = "mix";
  }
  a.duration = features.duration();
  a.hops = features.hops();
  a.frames = features.take_frames();
  if (detector) {
    a.voice_probability = detector->probabilities(voice_detector_inputs(a.hops, features.hop_mel()));
    a.voice_activity = voice_spans(a.voice_probability);
    a.frames.voice_probability = pool_hop_values(a.voice_probability, a.frames.fps, a.frames.frames());
  }
  if (own_beats) {
    const std::vector<HopFeature>& band = a.vocals_source == "mix" ? a.hops : mix_features.hops();
    std::vector<float> onset;
    onset.reserve(band.size());
    for (const auto& h : band) onset.push_back(h.onset_strength);
    a.beats = track_beats(onset, kHopSeconds);
  } else {
    a.beats = track_beats_file(options.accompaniment, progress.slice(front_span, 150, kProgressSteps));
    a.beats_source = "accompaniment";
  }
  progress(950, kProgressSteps, "lyrics");

  // With a detector and a band, vocal activity counts only inside the detector's voice spans (the
  // band's pitched instruments pass voicing and energy). Unaccompanied, where the pauses fall
  // silent, the phrases are the singing and stay as they are: there voicing and energy find the
  // voice better than the detector does (docs/VOICE.md).
  const SingingEvidence evidence = singing_evidence(a.hops);
  const bool accompanied = evidence.accompaniment >= 0.5;
  a.accompanied = accompanied;
  const auto voiced = [&](std::vector<Phrase> p) {
    return detector && accompanied ? intersect_phrases(p, a.voice_activity) : p;
  };
  a.phrases = voiced(detect_phrases(a.hops));
  if (detector && accompanied && a.phrases.empty()) {
    log_warn("no singing voice found in '{}' (the voice detector heard none): no lines are placed{}", audio.string(),
             lyrics ? "; if it is sung, give timed lyrics (LRC) or the vocal stem (--vocals)" : "");
  }
  const std::vector<Phrase> units = merge_phrases(a.phrases, options.untexted_gap_s);
  if (!lyrics && options.asr && !options.asr->url.empty()) {
    lyrics = transcribe_audio(audio, *options.asr);
    a.lyrics_source = "asr";
  }
  if (lyrics && lyrics->timed()) {
    if (a.lyrics_source != "asr") a.lyrics_source = lyrics->format == LyricsFormat::kLrc ? "lrc" : "srt";
    a.lines = lines_from_timed(*lyrics, units, a.duration);
  } else if (lyrics) {
    a.lyrics_source = "aligned";
    std::vector<std::string> texts;
    for (const auto& l : lyrics->lines) texts.push_back(l.text);
    // Align on finer phrases: a rest between lines can be as short as a stop consonant.
    VocalActivityConfig fine;
    fine.max_silent_gap_s = kFineSilentGapS;
    fine.max_consonant_gap_s = kFineConsonantGapS;
    SingingEvidence heard = evidence;
    // The detector's probability as the singing evidence, its square root: on real voices it is
    // conservative (a sung hop at 0.1 is common), and a line must not lose such a stretch.
    if (detector)
      for (std::size_t j = 0; j < heard.level.size(); ++j) heard.level[j] = std::sqrt(a.voice_probability[j]);
    for (const auto& l : align_lyrics(texts, voiced(detect_phrases(a.hops, fine)), heard)) {
      a.lines.push_back({l.start, l.end, l.text, l.syllables, {}, l.confidence});
    }
    if (a.lines.empty() && !texts.empty()) {
      log_warn("no sung phrases found in '{}': the lyrics could not be aligned", audio.string());
    }
    warn_low_confidence(a.lines, audio);
  } else {
    for (const auto& u : units) a.lines.push_back({u.start, u.end, "", 0, {}});
  }

  time_lyric_phonemes(a, options.language);

  const double gate = vocal_gate_dbfs(a.hops);
  std::vector<AcousticDescriptors> described;
  for (auto& l : a.lines) described.push_back(describe_line(a.hops, a.phrases, gate, l.start, l.end, l.syllables));
  a.thresholds = options.thresholds ? *options.thresholds : singer_thresholds(described);
  discretise(described, a.thresholds);
  for (std::size_t i = 0; i < a.lines.size(); ++i) a.lines[i].descriptors = described[i];
  a.silence_rate = silence_rate(a.lines, a.phrases, a.duration);
  progress(kProgressSteps, kProgressSteps, "done");
  return a;
}

namespace {

nlohmann::json optional_number(const std::optional<double>& v, int decimals) {
  if (!v) return nullptr;
  const double scale = std::pow(10.0, decimals);
  return std::round(*v * scale) / scale;
}

nlohmann::json optional_level(const std::optional<Level>& v) {
  return v ? nlohmann::json(level_name(*v)) : nlohmann::json(nullptr);
}

double round_to(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

}  // namespace

nlohmann::json analysis_json(const Analysis& a) {
  nlohmann::json lines = nlohmann::json::array();
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    const auto& l = a.lines[i];
    const auto& d = l.descriptors;
    lines.push_back({
        {"index", i + 1},
        {"start", round_to(l.start, 3)},
        {"end", round_to(l.end, 3)},
        {"text", l.text},
        {"syllables", l.syllables},
        {"confidence", round_to(l.confidence, 3)},
        {"voiced_s", round_to(d.voiced_s, 3)},
        {"volume_dbfs", optional_number(d.volume_dbfs, 2)},
        {"pitch_hz", optional_number(d.pitch_hz, 2)},
        {"pitch_midi", d.pitch_hz ? optional_number(hz_to_midi(*d.pitch_hz), 2) : nlohmann::json(nullptr)},
        {"rate_syllables_per_s", optional_number(d.rate_syllables_per_s, 3)},
        {"volume", optional_level(d.volume)},
        {"pitch", optional_level(d.pitch)},
        {"rate", optional_level(d.rate)},
    });
  }
  nlohmann::json beats = nlohmann::json::array();
  for (double t : a.beats.times) beats.push_back(round_to(t, 3));
  nlohmann::json phrases = nlohmann::json::array();
  for (const auto& p : a.phrases) phrases.push_back({round_to(p.start, 3), round_to(p.end, 3)});
  nlohmann::json voice_activity = nlohmann::json::array();
  for (const auto& p : a.voice_activity) voice_activity.push_back({round_to(p.start, 3), round_to(p.end, 3)});
  nlohmann::json phonemes = nlohmann::json::array();
  for (const auto& p : a.phonemes)
    phonemes.push_back({{"start", round_to(p.start, 3)}, {"end", round_to(p.end, 3)}, {"phone", p.phone},
                        {"viseme", std::string(viseme_name(p.viseme))}, {"line", p.line + 1}, {"word", p.word + 1}});
  return {
      {"format", "think2sing-analysis"},
      {"version", 1},
      {"source",
       {{"path", a.source_path},
        {"format", a.source.format},
        {"sample_rate", a.source.sample_rate},
        {"channels", a.source.channels}}},
      {"analysis_sample_rate", kAnalysisSampleRate},
      {"duration_s", round_to(a.duration, 3)},
      {"fps", a.frames.fps},
      {"frames", a.frames.frames()},
      {"features_file", "features.t2sf"},
      {"lyrics_source", a.lyrics_source},
      {"lines", lines},
      {"thresholds", thresholds_to_json(a.thresholds)},
      {"tempo_bpm", round_to(a.beats.tempo_bpm, 2)},
      {"beats_source", a.beats_source},
      {"vocals", {{"source", a.vocals_source}, {"path", a.vocals_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.vocals_path)}}},
      {"beats", beats},
      {"silence_rate", round_to(a.silence_rate, 4)},
      {"phrases", phrases},
      {"voice_detector", a.voice_detector.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.voice_detector)},
      {"voice_activity", a.voice_detector.empty() ? nlohmann::json(nullptr) : voice_activity},
      {"accompanied", a.accompanied},
      {"language", a.language.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.language)},
      {"phonemes", phonemes},
      {"unknown_words", a.unknown_words},
  };
}

std::string lines_srt(const Analysis& a) {
  std::vector<SrtBlock> blocks;
  for (const auto& l : a.lines) {
    SrtBlock b;
    b.start = l.start;
    b.end = l.end;
    b.lines.push_back((l.text.empty() ? std::string() : l.text + "  ") + describe_levels(l.descriptors));
    blocks.push_back(std::move(b));
  }
  return write_srt(blocks);
}

void write_analysis(const Analysis& a, const std::filesystem::path& out_dir, const std::filesystem::path& frames_csv) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw UserError(fmt::format("cannot create output directory '{}': {}", out_dir.string(), ec.message()));
  write_file_atomic(out_dir / "analysis.json", analysis_json(a).dump(2) + "\n");
  write_file_atomic(out_dir / "lines.srt", lines_srt(a));
  write_frame_features(out_dir / "features.t2sf", a.frames);
  if (!frames_csv.empty()) write_file_atomic(frames_csv, frame_features_csv(a.frames));
}

}  // namespace t2s
