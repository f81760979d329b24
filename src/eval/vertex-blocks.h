#pragma once
// Walks the vertices of two motions side by side in blocks of frames, so that a metric over a
// 10-minute motion holds one block (block_frames * V * 3 floats per motion) at a time.
#include <algorithm>
#include <cstddef>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::eval_detail {

// Calls fn(a_vertices, b_vertices, begin, count) for frames [0, frames) of both motions, blocks of
// at most `block_frames` frames; vertices [count * V * 3], metres. `b` may be null (fn gets null).
template <typename Fn>
void for_each_vertex_block(const HeadModel& head, const MotionSequence& a, const MotionSequence* b,
                           HeadModel::SequenceOptions options, std::size_t frames, std::size_t block_frames, Fn fn) {
  block_frames = std::max<std::size_t>(1, block_frames);
  for (std::size_t begin = 0; begin < frames; begin += block_frames) {
    const std::size_t end = std::min(frames, begin + block_frames);
    const auto va = head.sequence_vertices(a, options, begin, end);
    if (b) {
      const auto vb = head.sequence_vertices(*b, options, begin, end);
      fn(va.data(), vb.data(), begin, end - begin);
    } else {
      fn(va.data(), static_cast<const float*>(nullptr), begin, end - begin);
    }
  }
}

}  // namespace t2s::eval_detail
