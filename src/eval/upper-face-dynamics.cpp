#include "think2sing/eval/upper-face-dynamics.h"

#include <algorithm>
#include <cmath>

#include "vertex-blocks.h"
#include "think2sing/core/error.h"
#include "think2sing/eval/motion-pair.h"

namespace t2s {

std::vector<int> upper_face_vertices(const HeadModel& head) {
  std::vector<int> u = head.region(HeadRegion::kForehead);
  const auto& eyes = head.region(HeadRegion::kEyeRegion);
  u.insert(u.end(), eyes.begin(), eyes.end());
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  return u;
}

UpperFaceDynamicsAccumulator::UpperFaceDynamicsAccumulator(const HeadModel& head)
    : upper_(upper_face_vertices(head)), stride_(head.num_vertices() * 3) {
  if (upper_.empty()) throw UserError("head '" + head.id() + "' has no forehead or eye region");
  const auto& t = head.template_vertices();
  for (int v : upper_)
    for (int c = 0; c < 3; ++c) template_.push_back(t[v * 3 + c]);
  sum_.assign(upper_.size(), 0.0);
  sum_sq_.assign(upper_.size(), 0.0);
  shift_.assign(upper_.size(), 0.0);
}

void UpperFaceDynamicsAccumulator::add(const float* vertices, std::size_t frames) {
  for (std::size_t t = 0; t < frames; ++t) {
    const float* x = vertices + t * stride_;
    for (std::size_t i = 0; i < upper_.size(); ++i) {
      const int v = upper_[i];
      double d2 = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double d = 1000.0 * (static_cast<double>(x[v * 3 + c]) - template_[i * 3 + c]);
        d2 += d * d;
      }
      if (frames_ == 0 && t == 0) shift_[i] = d2;  // shifted sums: exact zero for a still vertex
      const double s = d2 - shift_[i];
      sum_[i] += s;
      sum_sq_[i] += s * s;
    }
  }
  frames_ += frames;
}

double UpperFaceDynamicsAccumulator::dynamics_mm2() const {
  if (frames_ == 0) return 0.0;
  const double n = static_cast<double>(frames_);
  double total = 0.0;
  for (std::size_t i = 0; i < upper_.size(); ++i) {
    const double mean = sum_[i] / n;
    total += std::sqrt(std::max(0.0, sum_sq_[i] / n - mean * mean));
  }
  return total / static_cast<double>(upper_.size());
}

UpperFaceDynamics upper_face_dynamics_deviation(const HeadModel& head, const MotionSequence& gt,
                                                const MotionSequence& generated, std::size_t block_frames) {
  const std::size_t frames = compared_frames(gt, generated);
  UpperFaceDynamicsAccumulator a(head), b(head);
  eval_detail::for_each_vertex_block(head, gt, &generated, {.zero_global = true, .zero_neck = true}, frames, block_frames,
                                     [&](const float* x, const float* y, std::size_t, std::size_t n) {
                                       a.add(x, n);
                                       b.add(y, n);
                                     });
  UpperFaceDynamics r;
  r.frames = frames;
  r.gt_mm2 = a.dynamics_mm2();
  r.generated_mm2 = b.dynamics_mm2();
  r.fdd_mm2 = r.gt_mm2 - r.generated_mm2;
  return r;
}

}  // namespace t2s
