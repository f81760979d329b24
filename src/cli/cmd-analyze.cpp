// think2sing analyze: audio (+ lyrics) -> subtitle units with acoustic descriptors (paper §AGRA).
#include <cstdlib>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/core/log.h"

namespace t2s::cli {
namespace {
struct AnalyzeOptions {
  std::string audio;
  std::string lyrics;
  std::string language;
  std::string accompaniment;
  std::string vocals;
  bool separate_vocals = false;
  std::string voice_detector;
  std::string asr_url;
  std::string asr_model = "whisper-1";
  double asr_timeout_s = 300.0;
  std::string thresholds;
  std::string output;
  std::string frames;
  double fps = 30.0;
};

void run_analyze(const AnalyzeOptions& o) {
  AnalysisOptions options;
  options.fps = o.fps;
  options.lyrics = o.lyrics;
  options.language = o.language;
  options.accompaniment = o.accompaniment;
  options.vocals = o.vocals;
  options.separate_vocals = o.separate_vocals;
  options.voice_detector = o.voice_detector;
  if (!o.asr_url.empty()) {
    AsrConfig asr;
    asr.url = o.asr_url;
    asr.model = o.asr_model;
    asr.timeout_s = o.asr_timeout_s;
    // The key comes from the environment only, never a flag (it would land in shell history).
    if (const char* key = std::getenv("THINK2SING_ASR_API_KEY")) asr.api_key = key;
    options.asr = asr;
  }
  if (!o.thresholds.empty()) options.thresholds = load_thresholds(o.thresholds);
  ProgressBar bar("analyze", "steps");
  const Analysis analysis = analyze_audio(o.audio, options, bar.progress());
  bar.finish();
  write_analysis(analysis, o.output, o.frames);
  log_info("analyzed {:.1f} s: {} lines ({} lyrics), {} beats at {:.1f} BPM, silence rate {:.3f} -> {}",
           analysis.duration, analysis.lines.size(), analysis.lyrics_source, analysis.beats.times.size(),
           analysis.beats.tempo_bpm, analysis.silence_rate, o.output);
}
}  // namespace

void add_analyze_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = root.add_subcommand("analyze", "Audio (+ lyrics) -> timed lines with volume/pitch/rate descriptors, beats, features");
  add_audio_input(cmd, &o->audio);
  add_lyrics_option(cmd, &o->lyrics);
  add_language_option(cmd, &o->language);
  add_vocals_options(cmd, &o->vocals, &o->separate_vocals);
  cmd->add_option("--voice-detector", o->voice_detector,
                  "Singing-voice detector file (think2sing train-voice), or 'none' for the hand-made cues alone "
                  "(default: the shipped one)")
      ->envname("THINK2SING_VOICE_DETECTOR");
  cmd->add_option("--accompaniment", o->accompaniment, "Accompaniment/mix file for beat tracking (default: the input itself)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--asr-url", o->asr_url, "OpenAI-compatible transcription endpoint base URL, used when no lyrics are given")
      ->envname("THINK2SING_ASR_URL");
  cmd->add_option("--asr-model", o->asr_model, "Model name sent to the transcription endpoint")->envname("THINK2SING_ASR_MODEL");
  cmd->add_option("--asr-timeout", o->asr_timeout_s, "Overall deadline for the transcription, seconds (upload and answer)")
      ->check(CLI::Range(1.0, 3600.0));
  cmd->add_option("--thresholds", o->thresholds, "Global acoustic thresholds (JSON) for an unseen singer; default: this song's percentiles")
      ->check(CLI::ExistingFile);
  add_fps_option(cmd, &o->fps);
  cmd->add_option("--frames", o->frames, "Also write per-frame features as CSV to this path");
  add_output_option(cmd, &o->output, "directory (analysis.json, lines.srt, features.t2sf)");
  registry.add(cmd, [o] { run_analyze(*o); });
}

}  // namespace t2s::cli
