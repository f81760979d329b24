#include "options.h"

#include <cstdlib>

#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s::cli {

UiSettings& ui_settings() {
  static UiSettings settings;
  return settings;
}

int worker_threads() { return resolve_worker_count(ui_settings().threads); }

CLI::Option* add_output_option(CLI::App* app, std::string* value, const std::string& what, bool required) {
  auto* opt = app->add_option("-o,--output", *value, "Output " + what);
  if (required) opt->required();
  return opt;
}

CLI::Option* add_audio_input(CLI::App* app, std::string* value) {
  return app->add_option("audio", *value, "Singing recording (wav, flac, ogg, mp3; any rate and channel count)")
      ->required()
      ->check(CLI::ExistingFile);
}

CLI::Option* add_motion_input(CLI::App* app, std::string* value) {
  return app->add_option("motion", *value, "Motion file (.npz, FLAME layout; see docs/FORMATS.md)")
      ->required()
      ->check(CLI::ExistingFile);
}

CLI::Option* add_lyrics_option(CLI::App* app, std::string* value) {
  return app->add_option("--lyrics", *value, "Lyrics: timed LRC/SRT (trusted) or plain text (aligned automatically)")
      ->check(CLI::ExistingFile);
}

CLI::Option* add_language_option(CLI::App* app, std::string* value) {
  return app->add_option("--language", *value,
                         "The lyrics' language (ISO 639-1: en, es, ja, ...) for their phonemes (espeak-ng); empty = detected");
}

void add_vocals_options(CLI::App* app, std::string* stem, bool* separate) {
  auto* vocals = app->add_option("--vocals", *stem,
                                 "Isolated vocal stem of this song (same start and length): analysis from it, no "
                                 "separation; beats, playback and video from the input")
                     ->check(CLI::ExistingFile);
  app->add_flag("--separate-vocals", *separate,
                "Analyse a vocal estimate of the input (centre, harmonic-percussive, f0 comb) instead of the input as it is")
      ->envname("THINK2SING_SEPARATE_VOCALS")
      ->excludes(vocals);
}

CLI::Option* add_model_option(CLI::App* app, std::string* value) {
  return app->add_option("--model", *value, "Model checkpoint; empty = the embedded default model in models/")
      ->envname("THINK2SING_MODEL");
}

CLI::Option* add_index_option(CLI::App* app, std::string* value) {
  return app->add_option("--index", *value, "AGRA retrieval index (index.sqlite); empty = the model's own index")
      ->envname("THINK2SING_INDEX");
}

CLI::Option* add_head_option(CLI::App* app, std::string* value) {
  return app->add_option("--head", *value, "Head model: ict-facekit (the scanned head shown by default), t2s-head-v1 (the head the model measures with) or flame:PATH.npz")
      ->envname("THINK2SING_HEAD");
}

CLI::Option* add_seed_option(CLI::App* app, std::uint64_t* value) {
  return app->add_option("--seed", *value, "Random seed; the same inputs and seed give the same output");
}

CLI::Option* add_fps_option(CLI::App* app, double* value) {
  return app->add_option("--fps", *value, "Motion frame rate (frames per second)")->check(CLI::Range(1.0, 240.0));
}

CLI::Option* add_subtitles_option(CLI::App* app, std::string* value) {
  return app->add_option("--subtitles", *value, "Motion subtitles (.srt) to use instead of reasoning them")
      ->check(CLI::ExistingFile);
}

CLI::Option* add_guidance_option(CLI::App* app, double* value) {
  return app->add_option("--guidance", *value, "Classifier-free guidance weight on the subtitles of every region (1 = none; without it each region has its default, see --region-guidance)")
      ->check(CLI::Range(0.0, 20.0));
}

CLI::Option* add_region_guidance_option(CLI::App* app, std::string* value) {
  return app
      ->add_option("--region-guidance", *value,
                   "Guidance weights of single regions, e.g. 'eyebrows=3,mouth=2' (regions: eyebrows, eyes, mouth, neck; "
                   "the others keep --guidance)")
      ->check([](const std::string& v) {
        try {
          std::array<double, 4> w{};
          parse_region_guidance(v, &w);
          return std::string();
        } catch (const UserError& e) {
          return std::string(e.what());
        }
      });
}

CLI::Option* add_free_jaw_option(CLI::App* app, bool* value) {
  return app->add_flag("--free-jaw", *value,
                       "Leave the jaw as the generator made it (by default it closes where the song is quiet and stays open through sung notes)")
      ->envname("THINK2SING_FREE_JAW");
}

CLI::Option* add_audio_mouth_option(CLI::App* app, bool* value) {
  return app->add_flag("--audio-mouth", *value,
                       "The mouth from the audio only: ignore the lyrics' phonemes (the articulation layer is off)");
}

void parse_region_guidance(const std::string& text, std::array<double, 4>* weights) {
  std::size_t pos = 0;
  while (pos <= text.size() && !text.empty()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t eq = item.find('=');
    const auto region = eq == std::string::npos ? std::nullopt : parse_region(item.substr(0, eq));
    if (!region) throw UserError("--region-guidance: '" + item + "' is not REGION=WEIGHT (eyebrows, eyes, mouth, neck)");
    double w = 0.0;
    try {
      std::size_t used = 0;
      w = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw UserError("--region-guidance: '" + item.substr(eq + 1) + "' is not a number");
    }
    if (!(w >= 0.0 && w <= 20.0)) throw UserError("--region-guidance: weight " + item.substr(eq + 1) + " is not in [0, 20]");
    (*weights)[static_cast<std::size_t>(*region)] = w;
    pos = comma + 1;
  }
}

CLI::Option* add_steps_option(CLI::App* app, int* value) {
  return app->add_option("--steps", *value, "DDIM sampling steps")->check(CLI::Range(1, 1000));
}

CLI::Option* add_device_option(CLI::App* app, std::string* value) {
  return app
      ->add_option("--device", *value, "Compute device: auto (CUDA when this build has it and a GPU is present), cpu, cuda, cuda:N")
      ->envname("THINK2SING_DEVICE")
      ->check([](const std::string& v) {
        if (v == "auto" || v == "cpu" || v == "cuda") return std::string();
        if (v.rfind("cuda:", 0) == 0 && v.size() > 5 && v.find_first_not_of("0123456789", 5) == std::string::npos)
          return std::string();
        return std::string("expected auto, cpu, cuda or cuda:N");
      });
}

void add_llm_options(CLI::App* app, LlmOptions* o) {
  app->add_option("--llm-url", o->url, "OpenAI-compatible endpoint base URL (e.g. http://127.0.0.1:8080/v1); empty = offline reasoner")
      ->envname("THINK2SING_LLM_URL");
  app->add_option("--llm-model", o->model, "Model name sent to the LLM endpoint")->envname("THINK2SING_LLM_MODEL");
  app->add_flag("--offline", o->offline, "Use the offline reasoner even when an LLM is configured");
  app->add_option("--llm-timeout", o->timeout_s, "Overall deadline for the LLM, seconds")->check(CLI::Range(1.0, 3600.0));
  app->add_option("--rounds", o->rounds, "Maximum Sing-CoT validation/feedback rounds")->check(CLI::Range(1, 10));
}

std::optional<LlmConfig> llm_config(const LlmOptions& o) {
  if (o.url.empty() || o.offline) return std::nullopt;
  LlmConfig config;
  config.url = o.url;
  config.model = o.model;
  // The key comes from the environment only, never a flag (it would land in shell history).
  if (const char* key = std::getenv("THINK2SING_LLM_API_KEY")) config.api_key = key;
  config.deadline_s = o.timeout_s;
  config.request_timeout_s = o.timeout_s;
  config.cache = default_llm_cache_path();
  return config;
}

}  // namespace t2s::cli
