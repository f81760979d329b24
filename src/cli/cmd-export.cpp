// think2sing export: motion.npz -> glb | livelink | npz | obj-seq.
#include <chrono>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/export/avatar.h"
#include "think2sing/export/gltf-export.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/export/obj-sequence.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/head/display-head.h"
#include "think2sing/head/ict-head.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::cli {
namespace {
struct ExportOptions {
  std::string motion;
  std::string format = "glb";
  std::string head;
  std::string avatar;
  std::string output;
};

bool is_flame(const std::string& id) { return id.rfind("flame", 0) == 0; }

// The head to export with: --head when given (it must be the motion's kind of head), else the
// head the motion names.
std::shared_ptr<const HeadModel> export_head(const ExportOptions& o, const MotionSequence& motion) {
  const std::string& made_for = motion.head_model;
  if (o.head.empty()) {
    if (made_for == kBuiltinHeadId || (made_for.rfind("flame:", 0) == 0 && made_for.size() > 6)) {
      return load_head_model(made_for);
    }
    if (made_for == "unknown") {
      throw UserError("'" + o.motion + "' does not name its head model: pass --head " + std::string(kBuiltinHeadId) +
                      " or --head flame:PATH.npz");
    }
    if (is_flame(made_for)) {
      throw UserError("'" + o.motion + "' was made for FLAME head '" + made_for +
                      "': pass the FLAME model with --head flame:PATH.npz (see docs/HEAD.md)");
    }
    throw UserError("'" + o.motion + "' names head '" + made_for + "', which think2sing cannot load: pass --head " +
                    std::string(kBuiltinHeadId) + " or --head flame:PATH.npz");
  }
  auto head = load_head_model(o.head);
  const bool compatible = made_for == "unknown" || made_for == head->id() || (is_flame(made_for) && is_flame(head->id()));
  if (!compatible) {
    throw UserError("'" + o.motion + "' was made for head '" + made_for + "', not '" + head->id() +
                    "': leave out --head, or give a motion made for that head");
  }
  return head;
}

// The head and motion to export: a motion made for an ARKit-named head is shown on the ICT head
// in a mesh (glb, obj-seq) by default, like render, and drives any ARKit-named head --head names;
// other motions, and Live Link's columns, export on the head they name (export_head).
ShownMotion export_target(const ExportOptions& o, const MotionSequence& motion) {
  const bool arkit_motion = motion.head_model == kBuiltinHeadId || motion.head_model == kIctHeadId;
  const bool mesh = o.format == "glb" || o.format == "obj-seq";
  if (arkit_motion && (o.head.empty() ? mesh : !load_head_model(o.head)->expression_names().empty())) {
    return show_motion(motion, o.head);
  }
  return {export_head(o, motion), motion};
}

void run_export(const ExportOptions& o) {
  MotionSequence motion = read_motion(o.motion);
  if (o.format == "npz") {
    // npz -> npz normalises any accepted motion file (float64, missing optional keys) into the
    // canonical layout of docs/FORMATS.md.
    write_motion(o.output, motion);
    log_info("wrote {} ({} frames at {} fps, {} expression coefficients)", o.output, motion.frames(), motion.fps,
             motion.num_expressions);
    return;
  }
  if (!o.avatar.empty()) {
    if (o.format != "glb") throw UserError("--avatar drives a glTF avatar: it needs --format glb, not " + o.format);
    const auto start = std::chrono::steady_clock::now();
    const AvatarReport report = write_driven_avatar(o.avatar, o.output, motion, *motion_head(motion));
    log_info("{}", avatar_summary(report, o.avatar));
    log_info("wrote {} ({} frames at {} fps, {:.2f} s)", o.output, motion.frames(), motion.fps,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return;
  }
  const ShownMotion target = export_target(o, motion);
  const auto& head = target.head;
  motion = target.motion;
  const auto start = std::chrono::steady_clock::now();
  if (o.format == "glb") {
    write_glb(o.output, motion, *head);
  } else if (o.format == "livelink") {
    write_livelink_csv(o.output, motion, *head);
  } else if (o.format == "obj-seq") {
    ProgressBar bar("export obj-seq", "frames");
    write_obj_sequence(o.output, motion, *head, bar.progress());
    bar.finish();
  } else {
    throw UserError("unknown export format '" + o.format + "'");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log_info("wrote {} ({}, {} frames at {} fps, head {}, {:.2f} s)", o.output, o.format, motion.frames(), motion.fps,
           head->id(), seconds);
}
}  // namespace

void add_export_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = root.add_subcommand("export", "Motion -> glTF binary, Live Link Face CSV, canonical npz, or OBJ sequence");
  add_motion_input(cmd, &o->motion);
  cmd->add_option("--format", o->format,
                  "Output format: glb (skinned, morphing head + animation; glTF 2.0), livelink (Live Link Face CSV "
                  "for Unreal; ARKit-named heads), npz (canonical motion file), obj-seq (one OBJ per frame into "
                  "the directory -o); glb and obj-seq show the ICT head unless --head names another")
      ->check(CLI::IsMember({"glb", "livelink", "npz", "obj-seq"}))
      ->capture_default_str();
  add_head_option(cmd, &o->head);  // empty: glb and obj-seq on the ICT head, livelink on the head the motion names
  cmd->add_option("--avatar", o->avatar,
                  "Your own avatar (glTF 2.0 binary or VRM) with ARKit-named morph targets: written to -o untouched "
                  "but for an animation of those targets and its head bone")
      ->check(CLI::ExistingFile);
  add_output_option(cmd, &o->output, "file (or directory for obj-seq)");
  registry.add(cmd, [o] { run_export(*o); });
}

}  // namespace t2s::cli
