// think2sing animate: the main job. Song in, animated head out.
#include <memory>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/log.h"
#include "think2sing/pipeline/animate-job.h"

namespace t2s::cli {
namespace {
struct AnimateOptions {
  std::string audio;
  std::string lyrics;
  std::string language;
  bool audio_mouth = false;
  std::string vocals;
  bool separate_vocals = false;
  std::string subtitles;
  std::string model;
  std::string index;
  LlmOptions llm;
  std::uint64_t seed = 0;
  double guidance = GenerateOptions{}.guidance;
  bool guidance_given = false;  // --guidance: every region
  std::string region_guidance;
  int steps = GenerateOptions{}.steps;
  int overlap = GenerateOptions{}.overlap;
  std::string device = "auto";
  bool no_video = false;
  bool free_jaw = false;
  std::string head;
  std::string avatar;
  std::string output;
};

void run_animate_command(const AnimateOptions& o) {
  AnimateRequest r;
  r.audio = o.audio;
  r.lyrics = o.lyrics;
  r.language = o.language;
  r.articulate = !o.audio_mouth;
  r.vocals = o.vocals;
  r.separate_vocals = o.separate_vocals;
  r.subtitles = o.subtitles;
  r.model = o.model;
  r.index = o.index;
  r.llm = llm_config(o.llm);
  r.rounds = o.llm.rounds;
  r.generate.seed = o.seed;
  r.generate.guidance = o.guidance;
  if (o.guidance_given) r.generate.region_guidance = {-1.0, -1.0, -1.0, -1.0};
  parse_region_guidance(o.region_guidance, &r.generate.region_guidance);
  r.generate.steps = o.steps;
  r.generate.jaw_follows_voice = !o.free_jaw;
  r.generate.overlap = o.overlap;
  r.device = o.device;
  r.video = !o.no_video;
  r.head = o.head;
  r.avatar = o.avatar;
  r.output_dir = o.output;
  std::unique_ptr<ProgressBar> bar;  // one bar per stage
  const AnimateResult result = run_animate(r, [&](const std::string& stage) {
    bar.reset();
    bar = std::make_unique<ProgressBar>(stage, stage == "generate" ? "windows" : stage == "video" ? "frames" : "steps");
    return bar->progress();
  });
  if (bar) bar->finish();
  for (const auto& f : result.files) log_info("wrote {}", f.string());
  log_info("animated {:.1f} s of audio in {:.1f} s (real-time factor {:.2f})", result.duration,
           result.run.at("total_s").get<double>(), result.run.at("real_time_factor").get<double>());
}
}  // namespace

void add_animate_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<AnimateOptions>();
  auto* cmd = root.add_subcommand("animate", "Song -> analysis, motion subtitles, motion.npz, head.glb, livelink.csv, preview.mp4");
  add_audio_input(cmd, &o->audio);
  add_lyrics_option(cmd, &o->lyrics);
  add_language_option(cmd, &o->language);
  add_audio_mouth_option(cmd, &o->audio_mouth);
  add_vocals_options(cmd, &o->vocals, &o->separate_vocals);
  add_subtitles_option(cmd, &o->subtitles);
  add_model_option(cmd, &o->model);
  add_index_option(cmd, &o->index);
  add_llm_options(cmd, &o->llm);
  add_seed_option(cmd, &o->seed);
  add_guidance_option(cmd, &o->guidance)->each([o](const std::string&) { o->guidance_given = true; });
  add_region_guidance_option(cmd, &o->region_guidance);
  add_steps_option(cmd, &o->steps);
  add_free_jaw_option(cmd, &o->free_jaw);
  cmd->add_option("--overlap", o->overlap,
                  "Frames shared by consecutive generation windows (inpainted and cross-faded); -1 = a quarter window")
      ->check(CLI::Range(-1, 4096));
  add_device_option(cmd, &o->device);
  cmd->add_flag("--no-video", o->no_video, "Skip preview.mp4");
  add_head_option(cmd, &o->head);  // the head head.glb and preview.mp4 show; empty: the ICT head
  cmd->add_option("--avatar", o->avatar,
                  "Your own avatar (glTF 2.0 binary or VRM) with ARKit-named morph targets, driven into avatar.glb")
      ->check(CLI::ExistingFile);
  add_output_option(cmd, &o->output, "directory");
  registry.add(cmd, [o] { run_animate_command(*o); });
}

}  // namespace t2s::cli
