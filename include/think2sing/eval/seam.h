#pragma once
// The seam statistic of windowed generation (long songs): is the motion at the joins between
// generation windows any rougher than inside them?
//
// Velocity v_t = || p_{t+1} - p_t ||_2 over a frame's parameter vector p = [expression, jaw, neck]
// (radians and expression units as stored). Join velocities are those of the frame pairs that
// straddle a join frame j (v_{j-1}); `inside` is every other frame pair.
//
// A seam makes the joins rougher than the rest: their mean velocity rises above the inside mean and
// more than 1 % of them exceed the inside 99th percentile. `seamless()` is that test with margins
// (mean_join <= 1.1 mean_inside, at most 1 + 2 % of joins above p99_inside). The stricter reading
// max_join <= p99_inside cannot hold for long songs even without any seam: with hundreds of joins
// drawn from the same distribution as the inside frames, about 1 % of them land on the fastest 1 %
// of motion (a blink takes 2-3 frames), so max_join is reported but not the criterion.
#include <vector>

#include "think2sing/motion/motion-file.h"

namespace t2s {

struct SeamStats {
  int joins = 0;              // join frames that fell inside the sequence
  double max_join = 0.0;      // largest velocity at a join
  double p99_inside = 0.0;    // 99th percentile of the other velocities
  double mean_inside = 0.0;
  double mean_join = 0.0;
  int joins_above_p99 = 0;    // joins whose velocity exceeds p99_inside
  bool seamless() const {
    return joins == 0 || (mean_join <= 1.1 * mean_inside && joins_above_p99 <= 1 + 0.02 * joins);
  }
};

// `joins`: frames where one window's contribution starts or ends (e.g. window starts and ends).
SeamStats seam_statistic(const MotionSequence& motion, const std::vector<int>& joins);

}  // namespace t2s
