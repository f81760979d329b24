#pragma once
// A ground-truth motion and a generated one compared frame by frame: both must have the same frame
// rate; the frames compared are the first min(T_gt, T_generated) (a generator may round the song's
// length to a frame differently).
#include <cstddef>

#include "think2sing/motion/motion-file.h"

namespace t2s {

// Frames compared. Throws UserError when the frame rates differ or either motion has no frame.
std::size_t compared_frames(const MotionSequence& gt, const MotionSequence& generated);

}  // namespace t2s
