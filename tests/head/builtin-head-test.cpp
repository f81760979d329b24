// Geometry of the built-in head t2s-head-v1, checked on the mesh itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "think2sing/head/builtin-head.h"
#include "think2sing/head/head-model.h"

namespace t2s {
namespace {

using Points = std::vector<float>;

const LinearHeadModel& head() {
  static const auto h = make_builtin_head();
  return *h;
}

std::vector<float> pose_vertices(const HeadPose& pose, const std::vector<std::pair<std::string, float>>& weights = {}) {
  const auto& names = head().expression_names();
  std::vector<float> psi(head().num_expressions(), 0.0f);
  for (const auto& [name, w] : weights) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    if (it != names.end()) psi[static_cast<std::size_t>(it - names.begin())] = w;
  }
  std::vector<float> v(head().num_vertices() * 3);
  head().vertices(pose, psi.data(), psi.size(), nullptr, 0, v.data());
  return v;
}

Points landmarks_of(const std::vector<float>& verts) {
  Points lm(kNumLandmarks * 3);
  head().landmarks68(verts.data(), lm.data());
  return lm;
}

float dist(const Points& p, int a, int b) {
  float s = 0.0f;
  for (int c = 0; c < 3; ++c) s += (p[a * 3 + c] - p[b * 3 + c]) * (p[a * 3 + c] - p[b * 3 + c]);
  return std::sqrt(s);
}

// Lid gaps (m) of the right eye (37/41, 38/40) and the left eye (43/47, 44/46).
std::pair<float, float> eye_gaps(const Points& lm) {
  return {0.5f * (dist(lm, 37, 41) + dist(lm, 38, 40)), 0.5f * (dist(lm, 43, 47) + dist(lm, 44, 46))};
}

// The vertex at the mirror image (-x, y, z) of each vertex, or -1.
std::vector<int> mirror_map(const std::vector<float>& v) {
  std::map<std::tuple<long, long, long>, int> index;
  auto key = [](float x, float y, float z) {
    return std::make_tuple(std::lround(x * 1e6), std::lround(y * 1e6), std::lround(z * 1e6));
  };
  const std::size_t n = v.size() / 3;
  for (std::size_t i = 0; i < n; ++i) index[key(v[i * 3], v[i * 3 + 1], v[i * 3 + 2])] = static_cast<int>(i);
  std::vector<int> m(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    auto it = index.find(key(-v[i * 3], v[i * 3 + 1], v[i * 3 + 2]));
    if (it != index.end()) m[i] = it->second;
  }
  return m;
}

TEST(BuiltinHead, SizeIdAndNames) {
  EXPECT_EQ(head().id(), "t2s-head-v1");
  EXPECT_GE(head().num_vertices(), 4000u);
  EXPECT_EQ(head().template_vertices().size(), head().num_vertices() * 3);
  EXPECT_EQ(load_head_model("t2s-head-v1").get(), load_head_model("t2s-head-v1").get());
  // At least 40 of ARKit's 52 names, spelled exactly as ARKit does.
  static const std::set<std::string> kArkit = {
      "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight", "cheekPuff",
      "cheekSquintLeft", "cheekSquintRight", "eyeBlinkLeft", "eyeBlinkRight", "eyeLookDownLeft", "eyeLookDownRight",
      "eyeLookInLeft", "eyeLookInRight", "eyeLookOutLeft", "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight",
      "eyeSquintLeft", "eyeSquintRight", "eyeWideLeft", "eyeWideRight", "jawForward", "jawLeft", "jawOpen", "jawRight",
      "mouthClose", "mouthDimpleLeft", "mouthDimpleRight", "mouthFrownLeft", "mouthFrownRight", "mouthFunnel",
      "mouthLeft", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft", "mouthPressRight", "mouthPucker",
      "mouthRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthSmileLeft",
      "mouthSmileRight", "mouthStretchLeft", "mouthStretchRight", "mouthUpperUpLeft", "mouthUpperUpRight",
      "noseSneerLeft", "noseSneerRight", "tongueOut"};
  const auto& names = head().expression_names();
  EXPECT_EQ(names.size(), head().num_expressions());
  EXPECT_GE(names.size(), 40u);
  for (const auto& n : names) EXPECT_TRUE(kArkit.count(n)) << n;
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST(BuiltinHead, ClosedMesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : head().faces()) {
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      ASSERT_NE(a, b);
      edges[{std::min(a, b), std::max(a, b)}]++;
    }
  }
  int bad = 0;
  for (const auto& [e, n] : edges) bad += n != 2;
  EXPECT_EQ(bad, 0) << "edges not shared by exactly two faces";
  // Every vertex is used.
  std::vector<bool> used(head().num_vertices(), false);
  for (const auto& f : head().faces()) for (int i : f) used[static_cast<std::size_t>(i)] = true;
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
}

TEST(BuiltinHead, LandmarkGeometry) {
  const auto lm = landmarks_of(head().template_vertices());
  // Nose tip is the most forward landmark; the chin the lowest.
  for (int l = 0; l < static_cast<int>(kNumLandmarks); ++l) {
    if (l != 30) EXPECT_LT(lm[l * 3 + 2], lm[30 * 3 + 2]) << "landmark " << l;
    if (l != 8) EXPECT_GT(lm[l * 3 + 1], lm[8 * 3 + 1]) << "landmark " << l;
  }
  // iBUG sides: image-left (landmark 0, 36, 48) is the subject's right, -x.
  EXPECT_LT(lm[0 * 3], 0.0f);
  EXPECT_LT(lm[36 * 3], lm[39 * 3]);
  EXPECT_LT(lm[48 * 3], lm[54 * 3]);
  // Order top to bottom: brows, eyes, nose tip, mouth, chin.
  EXPECT_GT(lm[19 * 3 + 1], lm[37 * 3 + 1]);
  EXPECT_GT(lm[41 * 3 + 1], lm[30 * 3 + 1]);
  EXPECT_GT(lm[30 * 3 + 1], lm[51 * 3 + 1]);
  EXPECT_GT(lm[57 * 3 + 1], lm[8 * 3 + 1]);
  // Neutral eyelid gap 9.5 +- 0.5 mm, both eyes; lips closed.
  const auto [right, left] = eye_gaps(lm);
  EXPECT_NEAR(right * 1000.0f, 9.5f, 0.5f);
  EXPECT_NEAR(left * 1000.0f, 9.5f, 0.5f);
  EXPECT_LT(dist(lm, 62, 66), 0.002f);
  // Realistic size: face height (chin to the top of the forehead mask) ~0.2 m, eye corners ~9 cm.
  float top = -1.0f;
  for (int v : head().region(HeadRegion::kForehead)) top = std::max(top, head().template_vertices()[static_cast<std::size_t>(v) * 3 + 1]);
  EXPECT_NEAR(top - lm[8 * 3 + 1], 0.2f, 0.03f);
  EXPECT_NEAR(dist(lm, 36, 45), 0.09f, 0.01f);
}

TEST(BuiltinHead, RegionMasks) {
  for (HeadRegion r : kAllHeadRegions) {
    const auto& m = head().region(r);
    EXPECT_FALSE(m.empty()) << head_region_name(r);
    EXPECT_TRUE(std::is_sorted(m.begin(), m.end())) << head_region_name(r);
    EXPECT_EQ(std::adjacent_find(m.begin(), m.end()), m.end()) << head_region_name(r);
  }
  const auto& lips = head().region(HeadRegion::kLips);
  const auto& mouth = head().region(HeadRegion::kMouth);
  EXPECT_TRUE(std::includes(mouth.begin(), mouth.end(), lips.begin(), lips.end()));
  EXPECT_GT(mouth.size(), lips.size());
  // Masks lie where their names say.
  const auto& t = head().template_vertices();
  auto mean_y = [&](HeadRegion r) {
    double s = 0.0;
    for (int v : head().region(r)) s += t[static_cast<std::size_t>(v) * 3 + 1];
    return s / static_cast<double>(head().region(r).size());
  };
  EXPECT_GT(mean_y(HeadRegion::kForehead), mean_y(HeadRegion::kEyebrows));
  EXPECT_GT(mean_y(HeadRegion::kEyebrows), mean_y(HeadRegion::kEyeRegion));
  EXPECT_GT(mean_y(HeadRegion::kEyeRegion), mean_y(HeadRegion::kNose));
  EXPECT_GT(mean_y(HeadRegion::kNose), mean_y(HeadRegion::kLips));
  EXPECT_GT(mean_y(HeadRegion::kLips), mean_y(HeadRegion::kNeck));
}

TEST(BuiltinHead, LeftRightSymmetry) {
  const auto& t = head().template_vertices();
  const auto m = mirror_map(t);
  EXPECT_EQ(std::count(m.begin(), m.end(), -1), 0) << "vertices without a mirror image";
  // Left/Right blendshape pairs are mirror images of each other.
  const auto& names = head().expression_names();
  const auto& dirs = head().data().exprdirs;
  const std::size_t e = names.size();
  int pairs = 0;
  for (std::size_t k = 0; k < e; ++k) {
    const std::string& n = names[k];
    if (n.size() < 4 || n.compare(n.size() - 4, 4, "Left") != 0) continue;
    const auto it = std::find(names.begin(), names.end(), n.substr(0, n.size() - 4) + "Right");
    ASSERT_NE(it, names.end()) << n;
    const std::size_t kr = static_cast<std::size_t>(it - names.begin());
    double worst = 0.0, norm = 0.0;
    for (std::size_t v = 0; v < m.size(); ++v) {
      if (m[v] < 0) continue;
      const std::size_t w = static_cast<std::size_t>(m[v]);
      worst = std::max<double>(worst, std::abs(dirs[(v * 3) * e + k] + dirs[(w * 3) * e + kr]));
      worst = std::max<double>(worst, std::abs(dirs[(v * 3 + 1) * e + k] - dirs[(w * 3 + 1) * e + kr]));
      worst = std::max<double>(worst, std::abs(dirs[(v * 3 + 2) * e + k] - dirs[(w * 3 + 2) * e + kr]));
      norm = std::max<double>(norm, std::abs(dirs[(v * 3 + 1) * e + k]) + std::abs(dirs[(v * 3) * e + k]) + std::abs(dirs[(v * 3 + 2) * e + k]));
    }
    EXPECT_LT(worst, 1e-6) << n;
    EXPECT_GT(norm, 1e-3) << n << " moves nothing";
    ++pairs;
  }
  EXPECT_GE(pairs, 15);
  // A Left shape moves the subject's left (+x) side more than the right.
  const auto lm_blink = landmarks_of(pose_vertices({}, {{"eyeBlinkLeft", 1.0f}}));
  const auto [right, left] = eye_gaps(lm_blink);
  EXPECT_LT(left, 0.002f);
  EXPECT_NEAR(right * 1000.0f, 9.5f, 0.5f);
}

TEST(BuiltinHead, ExpressionsDoWhatTheirNamesSay) {
  const auto neutral = landmarks_of(head().template_vertices());
  const auto blink = landmarks_of(pose_vertices({}, {{"eyeBlinkLeft", 1.0f}, {"eyeBlinkRight", 1.0f}}));
  EXPECT_LT(eye_gaps(blink).first, 0.002f);
  EXPECT_LT(eye_gaps(blink).second, 0.002f);
  const auto wide = landmarks_of(pose_vertices({}, {{"eyeWideLeft", 1.0f}}));
  EXPECT_GT(eye_gaps(wide).second - eye_gaps(neutral).second, 0.002f);
  const auto squint = landmarks_of(pose_vertices({}, {{"eyeSquintRight", 1.0f}}));
  EXPECT_GT(eye_gaps(squint).first, 0.004f);
  EXPECT_LT(eye_gaps(squint).first, 0.006f);
  const auto brows = landmarks_of(pose_vertices({}, {{"browInnerUp", 1.0f}}));
  EXPECT_GT(brows[21 * 3 + 1] - neutral[21 * 3 + 1], 0.006f);
  EXPECT_GT(brows[22 * 3 + 1] - neutral[22 * 3 + 1], 0.006f);
  const auto smile = landmarks_of(pose_vertices({}, {{"mouthSmileLeft", 1.0f}}));
  EXPECT_GT(smile[54 * 3 + 1] - neutral[54 * 3 + 1], 0.006f);  // the left corner rises
  EXPECT_LT(std::abs(smile[48 * 3 + 1] - neutral[48 * 3 + 1]), 0.001f);
  const auto frown = landmarks_of(pose_vertices({}, {{"mouthFrownRight", 1.0f}}));
  EXPECT_LT(frown[48 * 3 + 1] - neutral[48 * 3 + 1], -0.005f);
  // Jaw opening is the jaw joint: 0.3 rad parts the inner lips by >= 15 mm.
  HeadPose jaw;
  jaw.jaw = {0.3f, 0.0f, 0.0f};
  const auto open = landmarks_of(pose_vertices(jaw));
  EXPECT_GE(dist(open, 62, 66), 0.015f);
  EXPECT_LT(open[8 * 3 + 1], neutral[8 * 3 + 1] - 0.015f);
  EXPECT_NEAR(open[27 * 3 + 1], neutral[27 * 3 + 1], 1e-6f);  // the nose stays
}

TEST(BuiltinHead, NeckTurnsTheHead) {
  HeadPose turn;
  turn.neck = {0.0f, 0.5f, 0.0f};
  const auto v = pose_vertices(turn);
  const auto lm = landmarks_of(v);
  // Turning about +y moves the nose tip toward +x; the base of the neck stays.
  EXPECT_GT(lm[30 * 3], 0.03f);
  const auto& t = head().template_vertices();
  const std::size_t bottom = 0;
  std::size_t lowest = bottom;
  for (std::size_t i = 0; i < head().num_vertices(); ++i) if (t[i * 3 + 1] < t[lowest * 3 + 1]) lowest = i;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[lowest * 3 + c], t[lowest * 3 + c], 1e-6f);
}

TEST(BuiltinHead, Deterministic) {
  const auto a = build_builtin_head_data();
  const auto b = build_builtin_head_data();
  EXPECT_EQ(a.v_template, b.v_template);
  EXPECT_EQ(a.exprdirs, b.exprdirs);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.j_regressor, b.j_regressor);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.v_template, head().template_vertices());
}

}  // namespace
}  // namespace t2s
