// think2sing render: CPU rasterizer -> H.264 + AAC preview video; --gallery: stills of a head model.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/head/display-head.h"
#include "think2sing/head/head-model.h"
#include "think2sing/head/ict-head.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/render/head-gallery.h"
#include "think2sing/render/preview-video.h"

namespace t2s::cli {
namespace {
struct RenderOptions {
  std::string motion;
  std::string audio;
  std::string compare;
  std::string subtitles;
  std::string head;  // empty: the ICT head (head/display-head.h)
  int size = 512;
  bool gallery = false;
  std::string output;
};

void run_gallery(const RenderOptions& o) {
  auto head = load_head_model(o.head.empty() ? std::string(kIctHeadId) : o.head);
  const auto* linear = dynamic_cast<const LinearHeadModel*>(head.get());
  static const std::vector<float> kNoColors;
  const auto paths = write_head_gallery(*head, linear ? linear->vertex_colors() : kNoColors, o.output, o.size);
  for (const auto& p : paths) log_info("wrote {}", p.string());
}

void run_video(const RenderOptions& o) {
  if (o.motion.empty()) throw UserError("render: a motion file is required (or --gallery for stills of the head)");
  std::string ext = std::filesystem::path(o.output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".mp4") throw UserError("render: the output must be an .mp4 file, not '" + o.output + "'");
  if (o.size % 2) throw UserError("render: --size must be even (H.264 yuv420p), not " + std::to_string(o.size));

  const ShownMotion shown = show_motion(read_motion(o.motion), o.head);
  const MotionSequence& motion = shown.motion;
  const auto& head = shown.head;
  std::optional<MotionSequence> compare;
  PreviewVideoOptions options;
  options.audio = o.audio;
  options.size = o.size;
  options.threads = worker_threads();
  if (!o.compare.empty()) {
    compare = show_motion(read_motion(o.compare), head->id()).motion;
    options.compare = &*compare;
    options.label = std::filesystem::path(o.motion).stem().string();
    options.compare_label = std::filesystem::path(o.compare).stem().string();
  }
  if (!o.subtitles.empty()) options.subtitles = load_motion_subtitles(o.subtitles);

  ProgressBar bar("render", "frames");
  render_preview_video(o.output, motion, *head, options, bar.progress());
  bar.finish();
  log_info("rendered {:.1f} s ({} frames at {} fps, {}x{}{}) -> {}", motion.duration(),
           preview_frame_count(motion, options.fps), options.fps, compare ? 2 * o.size : o.size, o.size,
           o.audio.empty() ? ", silent" : "", o.output);
}

void run_render(const RenderOptions& o) {
  if (o.gallery) {
    run_gallery(o);
  } else {
    run_video(o);
  }
}
}  // namespace

void add_render_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = root.add_subcommand("render", "Motion -> preview video (MP4), optionally side by side and with subtitle captions");
  add_motion_input(cmd, &o->motion)->required(false);
  cmd->add_option("--audio", o->audio, "Audio track to mux into the video (cut or padded to the motion's length)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--compare", o->compare, "A second motion file shown side by side (frame width doubled)")
      ->check(CLI::ExistingFile);
  add_subtitles_option(cmd, &o->subtitles)->description("Motion subtitles (.srt): the current one of each region is drawn as a caption");
  add_head_option(cmd, &o->head);
  cmd->add_option("--size", o->size, "Frame width and height in pixels (even for a video)")->check(CLI::Range(64, 4096));
  cmd->add_flag("--gallery", o->gallery,
                "Instead of a video, write PNG stills of the head (front and 3/4 views at neutral and several "
                "expressions, plus contact-sheet.png) into the directory given by -o");
  add_output_option(cmd, &o->output, "video (.mp4), or directory with --gallery");
  registry.add(cmd, [o] { run_render(*o); });
}

}  // namespace t2s::cli
