#include "think2sing/eval/vertex-error.h"

#include <algorithm>
#include <cmath>

#include "vertex-blocks.h"
#include "think2sing/core/error.h"
#include "think2sing/eval/motion-pair.h"

namespace t2s {
namespace {

double distance_mm(const float* a, const float* b, int v) {
  const double dx = a[v * 3] - b[v * 3], dy = a[v * 3 + 1] - b[v * 3 + 1], dz = a[v * 3 + 2] - b[v * 3 + 2];
  return 1000.0 * std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

VertexErrorAccumulator::VertexErrorAccumulator(const HeadModel& head)
    : lips_(head.region(HeadRegion::kLips)), face_(head.region(HeadRegion::kFace)) {
  // A head without the masks would make the metrics meaningless rather than zero.
  if (lips_.empty() || face_.empty()) throw UserError("head '" + head.id() + "' has no lips or face region");
  vertex_stride_ = head.num_vertices() * 3;
}

void VertexErrorAccumulator::add(const float* gt, const float* generated, std::size_t frames) {
  for (std::size_t t = 0; t < frames; ++t) {
    const float* a = gt + t * vertex_stride_;
    const float* b = generated + t * vertex_stride_;
    double max_d = 0.0;
    for (int v : lips_) max_d = std::max(max_d, distance_mm(a, b, v));
    double face = 0.0;
    for (int v : face_) face += distance_mm(a, b, v);
    lve_sum_ += max_d;
    lve_sq_sum_ += max_d * max_d;  // the max of squares is the square of the max
    fve_sum_ += face / static_cast<double>(face_.size());
  }
  frames_ += frames;
}

VertexErrors VertexErrorAccumulator::result() const {
  VertexErrors e;
  e.frames = frames_;
  if (frames_ == 0) return e;
  const double n = static_cast<double>(frames_);
  e.lve_mm = lve_sum_ / n;
  e.lve_sq_mm2 = lve_sq_sum_ / n;
  e.fve_mm = fve_sum_ / n;
  return e;
}

VertexErrors vertex_errors(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                           std::size_t block_frames) {
  const std::size_t frames = compared_frames(gt, generated);
  VertexErrorAccumulator acc(head);
  eval_detail::for_each_vertex_block(head, gt, &generated, {.zero_global = true, .zero_neck = true}, frames, block_frames,
                                     [&](const float* a, const float* b, std::size_t, std::size_t n) { acc.add(a, b, n); });
  return acc.result();
}

}  // namespace t2s
