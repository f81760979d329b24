// LVE, LVE_sq and FVE on constructed motions with known answers.
#include "think2sing/eval/vertex-error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval-fixtures.h"
#include "think2sing/core/error.h"

namespace t2s {
namespace {

using test::builtin_head;
using test::kFps;

// Displacement (mm) of every vertex when the jaw turns by `angle` about x, worked out from the
// model's arrays rather than by posing it: no pose correctives, so vertex v moves by
// w_jaw(v) * (R - I)(v - j_jaw), j_jaw = J_regressor row 2 applied to the template.
std::vector<double> jaw_displacement_mm(const LinearHeadModel& head, double angle) {
  const auto& d = head.data();
  EXPECT_TRUE(d.posedirs.empty()) << "the rigid-jaw answer assumes no pose correctives";
  const std::size_t n = d.num_vertices;
  double j[3] = {0, 0, 0};
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) j[c] += d.j_regressor[2 * n + v] * d.v_template[v * 3 + c];
  const double cs = std::cos(angle), sn = std::sin(angle);
  std::vector<double> out(n);
  for (std::size_t v = 0; v < n; ++v) {
    const double y = d.v_template[v * 3 + 1] - j[1], z = d.v_template[v * 3 + 2] - j[2];
    const double dy = (cs - 1) * y - sn * z, dz = sn * y + (cs - 1) * z;  // (R_x - I) (v - j)
    out[v] = 1000.0 * d.weights[v * kNumJoints + 2] * std::sqrt(dy * dy + dz * dz);
  }
  return out;
}

TEST(VertexError, IdenticalMotionsGiveZero) {
  const auto head = builtin_head();
  const auto m = test::singing_motion(*head, 90);
  const auto e = vertex_errors(*head, m, m);
  EXPECT_EQ(e.frames, 90u);
  EXPECT_EQ(e.lve_mm, 0.0);
  EXPECT_EQ(e.lve_sq_mm2, 0.0);
  EXPECT_EQ(e.fve_mm, 0.0);
}

TEST(VertexError, GlobalAndNeckPoseDoNotCount) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 60);
  auto gen = gt;
  for (std::size_t t = 0; t < gen.frames(); ++t) {
    gen.neck_pose[t * 3 + 1] += 0.3f;
    gen.global_pose[t * 3] -= 0.2f;
  }
  const auto e = vertex_errors(*head, gt, gen);
  EXPECT_LT(e.lve_mm, 1e-6);
  EXPECT_LT(e.fve_mm, 1e-6);
}

TEST(VertexError, RigidJawRotationGivesKnownLipDisplacement) {
  const auto head = builtin_head();
  const auto& lin = test::linear(*head);
  // Frames alternate between two jaw angles, so the frame mean is checked too.
  const double angles[2] = {0.2, 0.05};
  auto gt = test::blank_motion(*head, 20), gen = gt;
  for (std::size_t t = 0; t < gen.frames(); ++t) gen.jaw_pose[t * 3] = static_cast<float>(angles[t % 2]);
  double lve = 0, lve_sq = 0, fve = 0;
  for (double a : angles) {
    const auto d = jaw_displacement_mm(lin, static_cast<float>(a));
    double mx = 0, face = 0;
    for (int v : head->region(HeadRegion::kLips)) mx = std::max(mx, d[v]);
    for (int v : head->region(HeadRegion::kFace)) face += d[v];
    lve += mx / 2, lve_sq += mx * mx / 2, fve += face / head->region(HeadRegion::kFace).size() / 2;
  }
  const auto e = vertex_errors(*head, gt, gen);
  // An opened jaw moves the lower lip by a centimetre or two (docs/HEAD.md: 0.3 rad -> >= 15 mm gap).
  EXPECT_GT(lve, 5.0);
  EXPECT_NEAR(e.lve_mm, lve, 1e-3 * lve);
  EXPECT_NEAR(e.lve_sq_mm2, lve_sq, 1e-3 * lve_sq);
  EXPECT_NEAR(e.fve_mm, fve, 1e-3 * fve);
  EXPECT_LT(e.fve_mm, e.lve_mm);  // the mean over the face is below the lips' maximum
}

TEST(VertexError, BlocksDoNotChangeTheResult) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 75), gen = test::singing_motion(*head, 75, 0.37);
  const auto whole = vertex_errors(*head, gt, gen, 1000);
  for (std::size_t block : {1u, 7u, 64u}) {
    const auto e = vertex_errors(*head, gt, gen, block);
    EXPECT_NEAR(e.lve_mm, whole.lve_mm, 1e-9 * whole.lve_mm) << block;
    EXPECT_NEAR(e.fve_mm, whole.fve_mm, 1e-9 * whole.fve_mm) << block;
  }
  EXPECT_GT(whole.lve_mm, 0.5);
}

TEST(VertexError, ComparesTheCommonFramesAtOneFrameRate) {
  const auto head = builtin_head();
  const auto gt = test::singing_motion(*head, 40);
  auto gen = test::singing_motion(*head, 50);
  EXPECT_EQ(vertex_errors(*head, gt, gen).frames, 40u);
  EXPECT_EQ(vertex_errors(*head, gt, gen).lve_mm, 0.0);  // the first 40 frames are the same
  gen.fps = 25.0f;
  EXPECT_THROW(vertex_errors(*head, gt, gen), UserError);
}

}  // namespace
}  // namespace t2s
