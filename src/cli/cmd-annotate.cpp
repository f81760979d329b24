// think2sing annotate: motion -> motion subtitles (supplementary §Motion Subtitle Annotation).
#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/annotate/annotator.h"
#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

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

void run_annotate(const AnnotateOptions& o) {
  MotionSequence motion = read_motion(o.motion);
  auto head = load_head_model(o.head);
  if (motion.num_expressions != head->num_expressions() && motion.num_expressions != 0) {
    throw UserError("'" + o.motion + "' has " + std::to_string(motion.num_expressions) + " expression coefficients but head '" +
                    head->id() + "' has " + std::to_string(head->num_expressions()) + "; pass the motion's own head with --head");
  }
  if (motion.head_model != "unknown" && motion.head_model != head->id()) {
    log_warn("'{}' was made for head '{}', annotating with '{}'", o.motion, motion.head_model, head->id());
  }
  AnnotationOptions options;
  options.seed = o.seed;
  options.canonical = o.canonical;
  ProgressBar bar("annotate", "frames");
  Annotation annotation = annotate_motion(*head, motion, options, bar.progress());
  bar.finish();
  ValidationRules rules;
  rules.duration = annotation.duration;
  auto subs = annotation.subtitles();
  auto issues = validate_subtitles(subs, rules);
  if (!issues.empty()) throw InternalError("annotation failed its own validation: " + format_issue(issues.front(), o.output));
  write_file_atomic(o.output, write_motion_subtitles(subs));
  if (!o.json.empty()) write_file_atomic(o.json, annotation_to_json(annotation));
  std::size_t per_region[4] = {};
  for (const auto& s : subs) ++per_region[static_cast<int>(s.region)];
  log_info("annotated {:.1f} s: {} eyebrows, {} eyes, {} mouth, {} neck subtitles -> {}", annotation.duration, per_region[0],
           per_region[1], per_region[2], per_region[3], o.output);
}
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
  registry.add(cmd, [o] { run_annotate(*o); });
}

}  // namespace t2s::cli
