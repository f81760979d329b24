// think2sing animate: the main job. Song in, animated head out.
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct AnimateOptions {
  std::string audio;
  std::string lyrics;
  std::string subtitles;
  std::string model;
  std::string index;
  LlmOptions llm;
  std::uint64_t seed = 0;
  double guidance = 1.5;
  int steps = 20;
  bool no_video = false;
  std::string output;
};
}  // namespace

void add_animate_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<AnimateOptions>();
  auto* cmd = root.add_subcommand("animate", "Song -> analysis, motion subtitles, motion.npz, head.glb, livelink.csv, preview.mp4");
  add_audio_input(cmd, &o->audio);
  add_lyrics_option(cmd, &o->lyrics);
  add_subtitles_option(cmd, &o->subtitles);
  add_model_option(cmd, &o->model);
  add_index_option(cmd, &o->index);
  add_llm_options(cmd, &o->llm);
  add_seed_option(cmd, &o->seed);
  add_guidance_option(cmd, &o->guidance);
  add_steps_option(cmd, &o->steps);
  cmd->add_flag("--no-video", o->no_video, "Skip preview.mp4");
  add_output_option(cmd, &o->output, "directory");
  registry.add(cmd, [o] { not_built("animate"); });
}

}  // namespace t2s::cli
