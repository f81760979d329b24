#pragma once
// ARKit's blendshape weights live in [0, 1]; a generator's can stray below 0 (a brow a little under
// rest) or above 1. One rule, applied by the generator to its motion and by the glb and Live Link
// exporters to what they write, so that motion.npz, head.glb and livelink.csv carry the same weights:
// a weight below 0 is a movement the other way and goes to the opposite channel (eyeBlink <-> eyeWide,
// mouthSmile <-> mouthFrown, browDown <-> browOuterUp on each side, browInnerUp below 0 to both
// browDowns), added to what that channel has; then every ARKit-named channel is clamped to [0, 1].
// Channels without an ARKit name (a FLAME basis) are left alone.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/motion/motion-file.h"

namespace t2s {

inline constexpr std::size_t kArkitChannels = 52;

// ARKit's 52 names in camelCase (eyeBlinkLeft, ..., tongueOut), Live Link Face's column order.
const std::array<std::string_view, kArkitChannels>& arkit_channel_names();

// `expression`: [frames, E] row-major; `names`: at least E names (the head's or the motion's).
void fold_to_arkit_range(float* expression, std::size_t frames, std::size_t E, const std::vector<std::string>& names);

// The motion's own weights, by its expression_names (nothing when it has none).
void fold_to_arkit_range(MotionSequence& motion);

}  // namespace t2s
