// think2sing render: CPU rasterizer -> H.264 + AAC preview video; --gallery: stills of a head model.
#include "commands.h"
#include "options.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/head/head-model.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/render/head-gallery.h"

namespace t2s::cli {
namespace {
struct RenderOptions {
  std::string motion;
  std::string audio;
  std::string compare;
  std::string subtitles;
  std::string head = "t2s-head-v1";
  int size = 512;
  bool gallery = false;
  std::string output;
};

void run_render(const RenderOptions& o) {
  if (!o.gallery) {
    if (o.motion.empty()) throw UserError("render: a motion file is required (or --gallery for stills of the head)");
    not_built("render");
  }
  auto head = load_head_model(o.head);
  const auto* linear = dynamic_cast<const LinearHeadModel*>(head.get());
  static const std::vector<float> kNoColors;
  const auto paths = write_head_gallery(*head, linear ? linear->vertex_colors() : kNoColors, o.output, o.size);
  for (const auto& p : paths) log_info("wrote {}", p.string());
}
}  // namespace

void add_render_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = root.add_subcommand("render", "Motion -> preview video (MP4), optionally side by side and with subtitle captions");
  add_motion_input(cmd, &o->motion)->required(false);
  cmd->add_option("--audio", o->audio, "Audio track to mux into the video")->check(CLI::ExistingFile);
  cmd->add_option("--compare", o->compare, "A second motion file shown side by side")->check(CLI::ExistingFile);
  add_subtitles_option(cmd, &o->subtitles);
  add_head_option(cmd, &o->head);
  cmd->add_option("--size", o->size, "Frame width and height in pixels")->check(CLI::Range(64, 4096));
  cmd->add_flag("--gallery", o->gallery,
                "Instead of a video, write PNG stills of the head (front and 3/4 views at neutral and several "
                "expressions, plus contact-sheet.png) into the directory given by -o");
  add_output_option(cmd, &o->output, "video (.mp4), or directory with --gallery");
  registry.add(cmd, [o] { run_render(*o); });
}

}  // namespace t2s::cli
