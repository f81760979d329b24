#include "think2sing/eval/seam.h"

#include <algorithm>
#include <cmath>

#include "think2sing/audio/acoustic-descriptors.h"

namespace t2s {

SeamStats seam_statistic(const MotionSequence& motion, const std::vector<int>& joins) {
  SeamStats s;
  const int T = static_cast<int>(motion.frames());
  const std::size_t E = motion.num_expressions;
  if (T < 2) return s;
  std::vector<char> is_join(static_cast<std::size_t>(T), 0);  // is_join[t]: pair (t, t + 1) straddles a join
  for (int j : joins)
    if (j >= 1 && j < T && !is_join[j - 1]) {
      is_join[j - 1] = 1;
      ++s.joins;
    }
  std::vector<double> inside, joined;
  for (int t = 0; t + 1 < T; ++t) {
    double sq = 0.0;
    auto add = [&](const std::vector<float>& v, std::size_t width) {
      for (std::size_t k = 0; k < width; ++k) {
        const double d = v[(t + 1) * width + k] - v[t * width + k];
        sq += d * d;
      }
    };
    add(motion.expression, E);
    add(motion.jaw_pose, 3);
    add(motion.neck_pose, 3);
    const double v = std::sqrt(sq);
    if (is_join[t]) joined.push_back(v);
    else inside.push_back(v);
  }
  if (!inside.empty()) {
    double sum = 0.0;
    for (double v : inside) sum += v;
    s.mean_inside = sum / static_cast<double>(inside.size());
    s.p99_inside = percentile(inside, 0.99);
  }
  for (double v : joined) {
    s.max_join = std::max(s.max_join, v);
    s.mean_join += v / static_cast<double>(joined.size());
    s.joins_above_p99 += v > s.p99_inside;
  }
  return s;
}

}  // namespace t2s
