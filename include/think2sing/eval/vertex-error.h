#pragma once
// Vertex errors against the ground truth (paper §Metrics, lip synchronization & facial accuracy).
// Both motions are posed on the same head with the global and neck pose zeroed (jaw and eyes kept),
// so head motion does not count as a lip or face error; x_{t,v}: ground truth, x^_{t,v}: generated,
// metres, reported in mm (x 1000). Over the T frames both motions have (the shorter length):
//
//   LVE    = 1/T sum_t max_{v in lips} || x_{t,v} - x^_{t,v} ||_2              mm
//            (the paper's "average maximum L2 of lip vertices per frame"; SingingHead, MMHead)
//   LVE_sq = 1/T sum_t max_{v in lips} || x_{t,v} - x^_{t,v} ||_2^2            mm^2
//            (FaceFormer / CodeTalker's code: the squared distance, often printed as "LVE")
//   FVE    = 1/(T |face|) sum_t sum_{v in face} || x_{t,v} - x^_{t,v} ||_2     mm
//
// lips and face are HeadModel::region(kLips) and region(kFace).
// Thread-safety: the functions are pure; an accumulator is not shared between threads.
#include <cstddef>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct VertexErrors {
  std::size_t frames = 0;  // frames compared
  double lve_mm = 0.0;
  double lve_sq_mm2 = 0.0;
  double fve_mm = 0.0;
};

// Streams blocks of the same frames of both motions (pose zeroed as above).
class VertexErrorAccumulator {
 public:
  explicit VertexErrorAccumulator(const HeadModel& head);
  // gt, generated: [frames * V * 3], metres.
  void add(const float* gt, const float* generated, std::size_t frames);
  VertexErrors result() const;

 private:
  std::vector<int> lips_, face_;
  std::size_t vertex_stride_ = 0;  // V * 3
  std::size_t frames_ = 0;
  double lve_sum_ = 0.0, lve_sq_sum_ = 0.0, fve_sum_ = 0.0;
};

// LVE, LVE_sq and FVE of `generated` against `gt` on `head`, walking both in blocks of
// `block_frames`. Throws UserError when the frame rates differ.
VertexErrors vertex_errors(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                           std::size_t block_frames = 256);

}  // namespace t2s
