// t2s-head-v1: the joints, skinning weights and joint regressor.
#include "builtin-head-builder.h"

#include <array>
#include <cmath>
#include <vector>

namespace t2s::builtin_head {

// Skinning: root (global) at the base of the neck, neck at the atlas, jaw at the temporomandibular
// joints, eyes at the eyeball centres.

namespace {
using rig::kNeckJoint;
using rig::kRootJoint;
const Vec kJawJoint(0.0, -0.006, -0.006);
}  // namespace

double HeadBuilder::jaw_weight(const Vec& p) const {
  // Below a line through the lip margins that rises behind the mouth corners toward the ears;
  // a hard split between the lips, soft across the cheeks, fading on the neck and behind the TMJ.
  const double ax = std::abs(p.x());
  const double beyond = std::max(0.0, ax - kMouthCornerX + 0.002);
  const double line = kStomionY + 0.55 * std::max(0.0, ax - kMouthCornerX);
  const double tau = 0.0002 + 0.5 * beyond;
  const double w = smoothstep(-tau, tau, line - p.y());
  return w * smoothstep(-0.030, 0.012, p.z()) * smoothstep(-0.160, -0.106, p.y());
}

void HeadBuilder::make_skinning(LinearHeadModelData& d) const {
  const std::size_t v = pos_.size();
  d.weights.assign(v * kNumJoints, 0.0f);
  std::vector<double> jaw(v, 0.0);
  for (std::size_t i = 0; i < v; ++i) {
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kSkin) jaw[i] = jaw_weight(pos_[i]);
  }
  for (std::size_t i = 0; i < v; ++i) {
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kMouthPocket) jaw[i] = inf.source >= 0 ? jaw[static_cast<std::size_t>(inf.source)] : 0.5;
  }
  for (std::size_t i = 0; i < v; ++i) {
    float* w = d.weights.data() + i * kNumJoints;
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kEyeball) {
      w[inf.eye == 1 ? 3 : 4] = 1.0f;
      continue;
    }
    const double head = smoothstep(-0.180, -0.115, pos_[i].y());
    const double rest = 1.0 - jaw[i];
    w[0] = static_cast<float>(rest * (1.0 - head));
    w[1] = static_cast<float>(rest * head);
    w[2] = static_cast<float>(jaw[i]);
  }

  // J_regressor: each joint an affine combination of four vertices no expression moves (two
  // poles and a left/right pair behind the ears), so the joints stay put for every psi.
  const int top = 0, bottom = num_skin_ - 1;
  int side = grid_index(0, 0);
  for (int i = 0; i < rows_; ++i) {
    const int g = grid_index(i, column_of(120.0 * kDeg));
    if (std::abs(pos_[static_cast<std::size_t>(g)].y()) < std::abs(pos_[static_cast<std::size_t>(side)].y())) side = g;
  }
  auto regress = [&](std::array<int, 4> ids, const Vec& target, float* row) {
    std::array<Vec, 4> points;
    std::array<std::size_t, 4> at;
    for (std::size_t k = 0; k < 4; ++k) {
      at[k] = static_cast<std::size_t>(ids[k]);
      points[k] = pos_[at[k]];
    }
    rig::regress_joint(points, at, target, row);
  };
  d.j_regressor.assign(kNumJoints * v, 0.0f);
  const std::array<int, 4> frame{top, bottom, side, mirror(side)};
  regress(frame, kRootJoint, d.j_regressor.data());
  regress(frame, kNeckJoint, d.j_regressor.data() + v);
  regress(frame, kJawJoint, d.j_regressor.data() + 2 * v);
  // Eyes: front pole, back pole and two equator points of each eyeball.
  for (int eye = 1; eye >= 0; --eye) {
    std::vector<int> ids;
    for (std::size_t i = 0; i < v; ++i) {
      if (info_[i].kind == Kind::kEyeball && info_[i].eye == eye) ids.push_back(static_cast<int>(i));
    }
    const Vec c(eye == 1 ? eye_centre_.x() : -eye_centre_.x(), eye_centre_.y(), eye_centre_.z());
    regress({ids.front(), ids.back(), ids[1 + 8 * 20], ids[1 + 8 * 20 + 5]}, c,
            d.j_regressor.data() + (eye == 1 ? 3 : 4) * v);
  }
}

}  // namespace t2s::builtin_head
