#include "think2sing/eval/motion-pair.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "think2sing/core/error.h"

namespace t2s {

std::size_t compared_frames(const MotionSequence& gt, const MotionSequence& generated) {
  if (std::abs(gt.fps - generated.fps) > 1e-3f * std::max(1.0f, gt.fps)) {
    throw UserError(fmt::format("cannot compare motions at different frame rates: ground truth {} fps, generated {} fps",
                                gt.fps, generated.fps));
  }
  if (gt.frames() == 0 || generated.frames() == 0) throw UserError("cannot compare an empty motion");
  return std::min(gt.frames(), generated.frames());
}

}  // namespace t2s
