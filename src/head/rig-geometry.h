#pragma once
// Geometry shared by the heads built here (builtin-head*.cpp, ict-head.cpp): a smooth ramp for
// weights and masks, and the joint regressor's rows.
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cstddef>

namespace t2s::rig {

// The root (global) joint at the base of the neck and the neck joint at the atlas, metres, in
// t2s-head-v1's frame; the ICT head is placed in that frame and uses the same two.
inline const Eigen::Vector3d kRootJoint(0.0, -0.190, -0.016);
inline const Eigen::Vector3d kNeckJoint(0.0, -0.062, -0.022);

// 0 below e0, 1 above e1, a cubic ramp between.
inline double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Adds to `row` (one J_regressor row over all vertices) the affine combination of the four vertices
// `ids` (at `points`) that lands on `target`: with vertices no expression moves, the joint stays put
// for every expression.
inline void regress_joint(const std::array<Eigen::Vector3d, 4>& points, const std::array<std::size_t, 4>& ids,
                          const Eigen::Vector3d& target, float* row) {
  Eigen::Matrix4d a;
  for (int k = 0; k < 4; ++k) {
    a.block<3, 1>(0, k) = points[static_cast<std::size_t>(k)];
    a(3, k) = 1.0;
  }
  const Eigen::Vector4d w = a.fullPivLu().solve(Eigen::Vector4d(target.x(), target.y(), target.z(), 1.0));
  for (int k = 0; k < 4; ++k) row[ids[static_cast<std::size_t>(k)]] += static_cast<float>(w[k]);
}

}  // namespace t2s::rig
