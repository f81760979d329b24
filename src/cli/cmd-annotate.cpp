// think2sing annotate: motion -> motion subtitles (supplementary §Motion Subtitle Annotation).
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct AnnotateOptions {
  std::string motion;
  std::string head = "t2s-head-v1";
  std::string output;
  std::string json;
  bool canonical = false;
  std::uint64_t seed = 0;
};
}  // namespace

void add_annotate_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<AnnotateOptions>();
  auto* cmd = root.add_subcommand("annotate", "Motion (.npz) -> motion subtitles (.srt) by the paper's annotation rules");
  add_motion_input(cmd, &o->motion);
  add_head_option(cmd, &o->head);
  add_output_option(cmd, &o->output, "motion subtitles (.srt)");
  cmd->add_option("--json", o->json, "Also write the detected events with their measurements as JSON");
  cmd->add_flag("--canonical", o->canonical, "One fixed synonym per meaning instead of a seeded choice");
  add_seed_option(cmd, &o->seed);
  registry.add(cmd, [o] { not_built("annotate"); });
}

}  // namespace t2s::cli
