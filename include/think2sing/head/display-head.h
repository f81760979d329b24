#pragma once
// The head a motion is shown on (render, animate's preview and head.glb, export --format glb, the
// studio). A motion is made for the head the model measures with (t2s-head-v1, or FLAME); it is
// shown on the ICT head unless the user names another, driven by ARKit names (arkit-weights.h).
#include <memory>
#include <string>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct ShownMotion {
  std::shared_ptr<const HeadModel> head;  // the head shown
  MotionSequence motion;                  // the motion driven onto it
};

// `requested`: --head, or empty for the default: the ICT head for a motion made for an ARKit-named
// head (t2s-head-v1, the ICT head; "unknown" reads as t2s-head-v1), the motion's own head otherwise
// (FLAME). Throws UserError when the motion's head cannot drive the requested one (a FLAME motion
// on an ARKit head, or the other way round).
ShownMotion show_motion(const MotionSequence& motion, const std::string& requested);

// The head shown for a motion made for `made_for` (the rule above), loaded; throws as show_motion().
std::shared_ptr<const HeadModel> shown_head(const std::shared_ptr<const HeadModel>& made_for, const std::string& requested);

// The head a motion was made for, loaded (its head_model; "unknown" = t2s-head-v1).
std::shared_ptr<const HeadModel> motion_head(const MotionSequence& motion);

}  // namespace t2s
