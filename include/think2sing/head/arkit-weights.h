#pragma once
// The motion as ARKit's 52 blendshape weights: the one reading of a motion that every ARKit-driven
// face shares — livelink.csv, the ICT head, a user's avatar. Per frame, in Live Link Face's order:
//   a coefficient of the same ARKit name (after fold_to_arkit_range), jawOpen also from the jaw's x
//   rotation (kJawOpenRadians = weight 1, added to a jawOpen coefficient if the head has one), each
//   clamped to [0, 1]; a channel the motion's head lacks is 0 and marked not driven.
// Names compare through arkit_key(): case and separators ignored, "_L"/"_R" read as Left/Right, so
// jawOpen, JawOpen and jaw_open, mouthSmile_L and mouthSmileLeft are one channel.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/arkit-range.h"  // kArkitChannels, arkit_channel_names()
#include "think2sing/motion/motion-file.h"

namespace t2s {

// Jaw rotation about x (radians) read as jawOpen = 1: the gallery's "jaw open" pose, 20 degrees.
// The articulation layer's jaw units and Live Link's JawOpen use the same constant.
inline constexpr float kJawOpenRadians = 0.35f;

// The comparison key of a blendshape name ("mouthSmile_L" -> "mouthsmileleft"), and the ARKit
// channel it names, if any.
std::string arkit_key(std::string_view name);
std::optional<std::size_t> arkit_channel(std::string_view name);

struct ArkitWeights {
  std::size_t frames = 0;
  std::vector<float> weights;                 // [frames * 52], in [0, 1]
  std::array<bool, kArkitChannels> driven{};  // the motion's head has the channel (jawOpen: always)
  float weight(std::size_t t, std::size_t c) const { return weights[t * kArkitChannels + c]; }
};

// `head`: the head the motion was made for (its expression names; the motion may have fewer
// coefficients). Throws UserError for a head without ARKit names (FLAME) or a motion with more
// coefficients than the head. Thread-safe.
ArkitWeights arkit_weights(const MotionSequence& motion, const HeadModel& head);

// The motion re-expressed for another ARKit-named head: every coefficient of `target` from
// arkit_weights(), the global and neck pose kept, and the jaw pose zeroed when `target` opens its
// jaw with a jawOpen blendshape (the ICT head). `target` == `made_for`: the motion unchanged.
MotionSequence drive_motion(const MotionSequence& motion, const HeadModel& made_for, const HeadModel& target);

}  // namespace t2s
