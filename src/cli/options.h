#pragma once
// Options shared by several subcommands, each declared once here (flag, help text,
// default, environment variable). A subcommand calls add_*_option to take one.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <array>
#include <string>

#include "think2sing/reasoning/llm-client.h"

namespace t2s::cli {

// Global UI settings, set by the root options before any subcommand runs.
struct UiSettings {
  bool quiet = false;
  bool verbose = false;
  int threads = 0;  // 0 = all cores
};
UiSettings& ui_settings();

// Worker threads for the CLI's parallel jobs: --threads when set, else every core (at least 1).
int worker_threads();

CLI::Option* add_output_option(CLI::App* app, std::string* value, const std::string& what, bool required = true);
CLI::Option* add_audio_input(CLI::App* app, std::string* value);  // positional, existing file
CLI::Option* add_motion_input(CLI::App* app, std::string* value);  // positional, existing .npz
CLI::Option* add_lyrics_option(CLI::App* app, std::string* value);
// --language CODE: the lyrics' language for their phonemes (AnalysisOptions::language).
CLI::Option* add_language_option(CLI::App* app, std::string* value);
// --vocals STEM and --separate-vocals (AnalysisOptions::vocals / separate_vocals).
void add_vocals_options(CLI::App* app, std::string* stem, bool* separate);
CLI::Option* add_model_option(CLI::App* app, std::string* value);
CLI::Option* add_index_option(CLI::App* app, std::string* value);
CLI::Option* add_head_option(CLI::App* app, std::string* value);
CLI::Option* add_seed_option(CLI::App* app, std::uint64_t* value);
CLI::Option* add_fps_option(CLI::App* app, double* value);
CLI::Option* add_subtitles_option(CLI::App* app, std::string* value);
CLI::Option* add_guidance_option(CLI::App* app, double* value);
// --region-guidance "eyebrows=3,mouth=2": per-region guidance weights (the others keep --guidance).
CLI::Option* add_region_guidance_option(CLI::App* app, std::string* value);
// --free-jaw: the jaw as Intensity2Motion made it, not gated by the voice (GenerateOptions::jaw_follows_voice).
CLI::Option* add_free_jaw_option(CLI::App* app, bool* value);
// --audio-mouth (animate, eval): no articulation layer.
CLI::Option* add_audio_mouth_option(CLI::App* app, bool* value);
// Parses that option's text into `weights` (Region order; entries not named are left as they are).
void parse_region_guidance(const std::string& text, std::array<double, 4>* weights);
CLI::Option* add_steps_option(CLI::App* app, int* value);
// --device auto|cpu|cuda|cuda:N (libtorch compute device; auto = CUDA when available).
CLI::Option* add_device_option(CLI::App* app, std::string* value);

// The LLM backend of Sing-CoT (OpenAI-compatible /v1/chat/completions) or the offline reasoner.
struct LlmOptions {
  std::string url;
  std::string model;
  bool offline = false;
  double timeout_s = 60.0;
  int rounds = 3;
};
void add_llm_options(CLI::App* app, LlmOptions* options);
// The LLM client configuration for the options (key from THINK2SING_LLM_API_KEY, the shared SQLite
// cache); empty when no URL is set or --offline is given.
std::optional<LlmConfig> llm_config(const LlmOptions& options);

}  // namespace t2s::cli
