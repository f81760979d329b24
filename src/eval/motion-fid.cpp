#include "think2sing/eval/motion-fid.h"

#include <algorithm>
#include <string>

#include "think2sing/core/error.h"

namespace t2s {

MotionFeatureMoments::MotionFeatureMoments(std::size_t num_expressions)
    : num_expressions_(num_expressions), frames_(num_expressions + 6), deltas_(num_expressions + 6) {}

std::vector<double> motion_feature(const MotionSequence& m, std::size_t t, std::size_t num_expressions) {
  std::vector<double> p(num_expressions + 6, 0.0);
  const std::size_t e = std::min(m.num_expressions, num_expressions);
  for (std::size_t k = 0; k < e; ++k) p[k] = m.expression[t * m.num_expressions + k];
  for (std::size_t c = 0; c < 3; ++c) {
    p[num_expressions + c] = m.jaw_pose[t * 3 + c];
    if (m.neck_pose.size() == m.jaw_pose.size()) p[num_expressions + 3 + c] = m.neck_pose[t * 3 + c];
  }
  return p;
}

void MotionFeatureMoments::add(const MotionSequence& motion, std::size_t frames) {
  if (motion.num_expressions > num_expressions_) {
    throw UserError("the motion has " + std::to_string(motion.num_expressions) +
                    " expression coefficients but the FID features have " + std::to_string(num_expressions_));
  }
  if (frames == 0 || frames > motion.frames()) frames = motion.frames();
  std::vector<double> previous, delta(dim());
  for (std::size_t t = 0; t < frames; ++t) {
    auto p = motion_feature(motion, t, num_expressions_);
    frames_.add(p.data());
    if (!previous.empty()) {
      for (std::size_t k = 0; k < p.size(); ++k) delta[k] = p[k] - previous[k];
      deltas_.add(delta.data());
    }
    previous = std::move(p);
  }
}

void MotionFeatureMoments::merge(const MotionFeatureMoments& other) {
  frames_.merge(other.frames_);
  deltas_.merge(other.deltas_);
}

MotionFid motion_fid(const MotionFeatureMoments& gt, const MotionFeatureMoments& generated) {
  if (gt.dim() != generated.dim()) throw UserError("FID: the ground truth and generated motions have different parameter counts");
  if (gt.deltas().count() < 2 || generated.deltas().count() < 2) {
    throw UserError("FID needs at least 3 frames of ground truth and of generated motion");
  }
  MotionFid r;
  r.gt_frames = gt.frames().count();
  r.generated_frames = generated.frames().count();
  r.fid_fm = frechet_distance(gt.frames(), generated.frames());
  r.fid_delta_fm = frechet_distance(gt.deltas(), generated.deltas());
  r.snd = r.fid_fm + r.fid_delta_fm;
  return r;
}

MotionFid motion_fid(const std::vector<MotionSequence>& gt, const std::vector<MotionSequence>& generated,
                     std::size_t num_expressions) {
  MotionFeatureMoments a(num_expressions), b(num_expressions);
  for (const auto& m : gt) a.add(m);
  for (const auto& m : generated) b.add(m);
  return motion_fid(a, b);
}

}  // namespace t2s
