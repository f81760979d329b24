#pragma once
// Freeze Rate (paper §Metrics): the percentage of generated frames whose movement is below the
// minimal movement, the threshold taken from the ground-truth sequence.
//
//   movement  m_t = 1/|F| sum_{v in F} || x_{t,v} - x_{t-1,v} ||_2   (mm; t = 1..T-1)
//             over the face vertices F = region(kFace), full pose by default (head motion is
//             motion too), i.e. the supplementary's region velocity vel_{r,i} over the face.
//   threshold tau = mean_t m^gt_t  (kGtMean, the paper: "the mean vertex displacement across each
//             ground truth sequence"), or the p-th percentile of the ground truth's non-zero
//             m^gt_t (kGtPercentile, a stricter "frozen" that only flags near-still frames).
//   Freeze Rate = 100 * |{ t in 1..T-1 : m^gen_t <= tau }| / (T - 1)     percent
//
// "<=" makes a still motion 100 % frozen even against a still ground truth (tau = 0). References:
// the ground truth's own rate under its own threshold (about half with kGtMean: movement is
// skewed, most frames move less than the mean), and the static mean-GT sequence (100 %).
// Thread-safety: pure functions; an accumulator is not shared between threads.
#include <cstddef>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct FreezeRateOptions {
  enum class Threshold { kGtMean, kGtPercentile };
  Threshold threshold = Threshold::kGtMean;
  double percentile = 0.05;            // kGtPercentile: fraction in [0, 1]
  HeadRegion region = HeadRegion::kFace;
  bool full_pose = true;               // false: global and neck zeroed (face motion only)
};

// Per-frame movement m_t from blocks of consecutive frames of one motion.
class MovementAccumulator {
 public:
  MovementAccumulator(const HeadModel& head, HeadRegion region);
  // vertices [frames * V * 3], metres; blocks must come in order.
  void add(const float* vertices, std::size_t frames);
  // m_1 .. m_{T-1}, mm (T - 1 values).
  const std::vector<double>& movement_mm() const { return movement_; }

 private:
  std::vector<int> region_;
  std::size_t stride_ = 0;
  std::vector<float> previous_;  // the last frame of the previous block (region vertices only)
  std::vector<double> movement_;
};

// m_t of the first `frames` frames of `motion` (all of them when frames is 0), mm.
std::vector<double> frame_movement_mm(const HeadModel& head, const MotionSequence& motion, const FreezeRateOptions& options,
                                      std::size_t frames = 0, std::size_t block_frames = 256);

// tau from the ground truth's movement curve (0 when it is empty).
double freeze_threshold_mm(const std::vector<double>& gt_movement_mm, const FreezeRateOptions& options);

// Frames with m_t <= tau among `movement_mm`.
std::size_t frozen_frames(const std::vector<double>& movement_mm, double threshold_mm);
// 100 * frozen / count (0 for an empty curve).
double freeze_rate_percent(const std::vector<double>& movement_mm, double threshold_mm);

struct FreezeRate {
  std::size_t frames = 0;        // movement samples (T - 1)
  std::size_t frozen = 0;        // generated frames at or below tau
  std::size_t gt_frozen = 0;     // ground-truth frames at or below tau
  double threshold_mm = 0.0;     // tau
  double rate_percent = 0.0;     // the metric
  double gt_rate_percent = 0.0;  // the ground truth's own rate (reference)
};

// From the two movement curves (the generated one may be longer or shorter; each counts its own).
FreezeRate freeze_rate(const std::vector<double>& gt_movement_mm, const std::vector<double>& generated_movement_mm,
                       const FreezeRateOptions& options);

// Over the frames both motions have. Throws UserError when the frame rates differ.
FreezeRate freeze_rate(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                       const FreezeRateOptions& options = {});

// The paper's "mean GT" baseline: every frame is the ground truth's mean parameter frame
// (expression, jaw, neck and global pose averaged over frames; axis-angle averaged componentwise,
// adequate for the small angles of a singer's head). Same length, fps and head id as `gt`.
MotionSequence mean_gt_sequence(const MotionSequence& gt);

}  // namespace t2s
