#include "think2sing/eval/freeze-rate.h"

#include <cmath>

#include "vertex-blocks.h"
#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/core/error.h"
#include "think2sing/eval/motion-pair.h"

namespace t2s {

MovementAccumulator::MovementAccumulator(const HeadModel& head, HeadRegion region)
    : region_(head.region(region)), stride_(head.num_vertices() * 3) {
  if (region_.empty()) {
    throw UserError("head '" + head.id() + "' has no " + std::string(head_region_name(region)) + " region");
  }
}

void MovementAccumulator::add(const float* vertices, std::size_t frames) {
  const std::size_t n = region_.size();
  std::vector<float> current(n * 3);
  for (std::size_t t = 0; t < frames; ++t) {
    const float* frame = vertices + t * stride_;
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) current[i * 3 + c] = frame[region_[i] * 3 + c];
    if (!previous_.empty()) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = current[i * 3] - previous_[i * 3], dy = current[i * 3 + 1] - previous_[i * 3 + 1],
                     dz = current[i * 3 + 2] - previous_[i * 3 + 2];
        sum += std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      movement_.push_back(1000.0 * sum / static_cast<double>(n));
    }
    previous_.swap(current);
    current.resize(n * 3);
  }
}

std::vector<double> frame_movement_mm(const HeadModel& head, const MotionSequence& motion, const FreezeRateOptions& options,
                                      std::size_t frames, std::size_t block_frames) {
  if (frames == 0 || frames > motion.frames()) frames = motion.frames();
  MovementAccumulator acc(head, options.region);
  const HeadModel::SequenceOptions pose{.zero_global = !options.full_pose, .zero_neck = !options.full_pose};
  eval_detail::for_each_vertex_block(head, motion, nullptr, pose, frames, block_frames,
                                     [&](const float* v, const float*, std::size_t, std::size_t n) { acc.add(v, n); });
  return acc.movement_mm();
}

double freeze_threshold_mm(const std::vector<double>& gt, const FreezeRateOptions& options) {
  if (gt.empty()) return 0.0;
  if (options.threshold == FreezeRateOptions::Threshold::kGtMean) {
    double sum = 0.0;
    for (double m : gt) sum += m;
    return sum / static_cast<double>(gt.size());
  }
  std::vector<double> moving;
  for (double m : gt)
    if (m > 0.0) moving.push_back(m);
  return moving.empty() ? 0.0 : percentile(std::move(moving), options.percentile);
}

std::size_t frozen_frames(const std::vector<double>& movement, double threshold) {
  std::size_t n = 0;
  for (double m : movement) n += m <= threshold;
  return n;
}

double freeze_rate_percent(const std::vector<double>& movement, double threshold) {
  return movement.empty() ? 0.0 : 100.0 * static_cast<double>(frozen_frames(movement, threshold)) / movement.size();
}

FreezeRate freeze_rate(const std::vector<double>& gt, const std::vector<double>& generated, const FreezeRateOptions& options) {
  FreezeRate r;
  r.threshold_mm = freeze_threshold_mm(gt, options);
  r.frames = generated.size();
  r.frozen = frozen_frames(generated, r.threshold_mm);
  r.gt_frozen = frozen_frames(gt, r.threshold_mm);
  r.rate_percent = freeze_rate_percent(generated, r.threshold_mm);
  r.gt_rate_percent = freeze_rate_percent(gt, r.threshold_mm);
  return r;
}

FreezeRate freeze_rate(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                       const FreezeRateOptions& options) {
  const std::size_t frames = compared_frames(gt, generated);
  return freeze_rate(frame_movement_mm(head, gt, options, frames), frame_movement_mm(head, generated, options, frames),
                     options);
}

MotionSequence mean_gt_sequence(const MotionSequence& gt) {
  MotionSequence m = gt;
  const std::size_t frames = gt.frames();
  if (frames == 0) return m;
  auto flatten = [frames](std::vector<float>& values, std::size_t width) {
    if (values.size() != frames * width) return;  // optional pose absent
    std::vector<double> mean(width, 0.0);
    for (std::size_t t = 0; t < frames; ++t)
      for (std::size_t k = 0; k < width; ++k) mean[k] += values[t * width + k];
    for (std::size_t t = 0; t < frames; ++t)
      for (std::size_t k = 0; k < width; ++k) values[t * width + k] = static_cast<float>(mean[k] / frames);
  };
  flatten(m.expression, gt.num_expressions);
  flatten(m.jaw_pose, 3);
  flatten(m.neck_pose, 3);
  flatten(m.global_pose, 3);
  return m;
}

}  // namespace t2s
