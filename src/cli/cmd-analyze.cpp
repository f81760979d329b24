// think2sing analyze: audio (+ lyrics) -> subtitle units with acoustic descriptors (paper §AGRA).
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct AnalyzeOptions {
  std::string audio;
  std::string lyrics;
  std::string accompaniment;
  std::string asr_url;
  std::string asr_model = "whisper-1";
  std::string thresholds;
  std::string output;
  std::string frames;
  double fps = 30.0;
};
}  // namespace

void add_analyze_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = root.add_subcommand("analyze", "Audio (+ lyrics) -> timed lines with volume/pitch/rate descriptors, beats, features");
  add_audio_input(cmd, &o->audio);
  add_lyrics_option(cmd, &o->lyrics);
  cmd->add_option("--accompaniment", o->accompaniment, "Accompaniment/mix file for beat tracking (default: the input itself)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--asr-url", o->asr_url, "OpenAI-compatible transcription endpoint base URL, used when no lyrics are given")
      ->envname("THINK2SING_ASR_URL");
  cmd->add_option("--asr-model", o->asr_model, "Model name sent to the transcription endpoint")->envname("THINK2SING_ASR_MODEL");
  cmd->add_option("--thresholds", o->thresholds, "Global acoustic thresholds (JSON) for an unseen singer; default: this song's percentiles")
      ->check(CLI::ExistingFile);
  add_fps_option(cmd, &o->fps);
  cmd->add_option("--frames", o->frames, "Also write per-frame features as CSV to this path");
  add_output_option(cmd, &o->output, "directory (analysis.json, lines.srt, features.t2sf)");
  registry.add(cmd, [o] { not_built("analyze"); });
}

}  // namespace t2s::cli
