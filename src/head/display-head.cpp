#include "think2sing/head/display-head.h"

#include "think2sing/core/error.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/head/ict-head.h"

namespace t2s {

std::shared_ptr<const HeadModel> motion_head(const MotionSequence& motion) {
  return load_head_model(motion.head_model == "unknown" ? std::string(kBuiltinHeadId) : motion.head_model);
}

std::shared_ptr<const HeadModel> shown_head(const std::shared_ptr<const HeadModel>& made_for, const std::string& requested) {
  if (requested.empty() && made_for->expression_names().empty()) return made_for;
  auto shown = load_head_model(requested.empty() ? std::string(kIctHeadId) : requested);
  if (shown->id() != made_for->id() && (made_for->expression_names().empty() || shown->expression_names().empty())) {
    throw UserError("a motion made for head '" + made_for->id() + "' cannot be shown on head '" + shown->id() +
                    "': one of them has no ARKit-named blendshapes (FLAME); leave out --head");
  }
  return shown;
}

ShownMotion show_motion(const MotionSequence& motion, const std::string& requested) {
  const auto made_for = motion_head(motion);
  const auto shown = shown_head(made_for, requested);
  if (shown->id() == made_for->id()) return {shown, motion};
  return {shown, drive_motion(motion, *made_for, *shown)};
}

}  // namespace t2s
