#pragma once
// The seam statistic of windowed generation (long songs): is the motion at the joins between
// generation windows any rougher than inside them?
//
// Velocity v_t = || p_{t+1} - p_t ||_2 over a frame's parameter vector p = [expression, jaw, neck]
// (radians and expression units as stored). Join velocities are those of the frame pairs that
// straddle a join frame j (v_{j-1}); `inside` is every other frame pair. The criterion used in
// tests and reports: max(join) <= p99(inside).
#include <vector>

#include "think2sing/motion/motion-file.h"

namespace t2s {

struct SeamStats {
  int joins = 0;              // join frames that fell inside the sequence
  double max_join = 0.0;      // largest velocity at a join
  double p99_inside = 0.0;    // 99th percentile of the other velocities
  double mean_inside = 0.0;
};

// `joins`: frames where one window's contribution starts or ends (e.g. window starts and ends).
SeamStats seam_statistic(const MotionSequence& motion, const std::vector<int>& joins);

}  // namespace t2s
