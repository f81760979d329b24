// think2sing render: CPU rasterizer -> H.264 + AAC preview video.
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct RenderOptions {
  std::string motion;
  std::string audio;
  std::string compare;
  std::string subtitles;
  std::string head = "t2s-head-v1";
  int size = 512;
  std::string output;
};
}  // namespace

void add_render_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = root.add_subcommand("render", "Motion -> preview video (MP4), optionally side by side and with subtitle captions");
  add_motion_input(cmd, &o->motion);
  cmd->add_option("--audio", o->audio, "Audio track to mux into the video")->check(CLI::ExistingFile);
  cmd->add_option("--compare", o->compare, "A second motion file shown side by side")->check(CLI::ExistingFile);
  add_subtitles_option(cmd, &o->subtitles);
  add_head_option(cmd, &o->head);
  cmd->add_option("--size", o->size, "Frame width and height in pixels")->check(CLI::Range(64, 4096));
  add_output_option(cmd, &o->output, "video (.mp4)");
  registry.add(cmd, [o] { not_built("render"); });
}

}  // namespace t2s::cli
