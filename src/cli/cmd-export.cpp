// think2sing export: motion.npz -> glb | livelink | npz | obj-seq.
#include "commands.h"
#include "options.h"
#include "think2sing/core/log.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::cli {
namespace {
struct ExportOptions {
  std::string motion;
  std::string format = "glb";
  std::string head;
  std::string output;
};

void run_export(const ExportOptions& o) {
  if (o.format != "npz") not_built("export --format " + o.format);
  // npz -> npz normalises any accepted motion file (float64, missing optional keys) into the
  // canonical layout of docs/FORMATS.md.
  MotionSequence motion = read_motion(o.motion);
  write_motion(o.output, motion);
  log_info("wrote {} ({} frames at {} fps, {} expression coefficients)", o.output, motion.frames(), motion.fps,
           motion.num_expressions);
}
}  // namespace

void add_export_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = root.add_subcommand("export", "Motion -> glTF binary, Live Link Face CSV, canonical npz, or OBJ sequence");
  add_motion_input(cmd, &o->motion);
  cmd->add_option("--format", o->format, "Output format")->check(CLI::IsMember({"glb", "livelink", "npz", "obj-seq"}));
  add_head_option(cmd, &o->head);
  add_output_option(cmd, &o->output, "file (or directory for obj-seq)");
  registry.add(cmd, [o] { run_export(*o); });
}

}  // namespace t2s::cli
