// The ICT head (head/ict-head.h), its file format's checks, and the ARKit reading of a motion that
// drives it (head/arkit-weights.h).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/head/display-head.h"
#include "think2sing/head/ict-head.h"

namespace t2s {
namespace {

const LinearHeadModel& ict() {
  static const auto h = make_ict_head();
  return *h;
}

std::filesystem::path head_file() { return std::filesystem::path(T2S_SOURCE_DIR) / "assets" / "heads" / std::string(kIctHeadFile); }

std::vector<float> pose_vertices(const HeadPose& pose, const std::vector<std::pair<std::string, float>>& weights = {}) {
  const auto& names = ict().expression_names();
  std::vector<float> psi(ict().num_expressions(), 0.0f);
  for (const auto& [name, w] : weights) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    if (it != names.end()) psi[static_cast<std::size_t>(it - names.begin())] = w;
  }
  std::vector<float> v(ict().num_vertices() * 3);
  ict().vertices(pose, psi.data(), psi.size(), nullptr, 0, v.data());
  return v;
}

TEST(IctHead, HasArkitsFiftyTwoBlendshapesAndEveryPart) {
  EXPECT_EQ(ict().id(), std::string(kIctHeadId));
  EXPECT_EQ(ict().num_vertices(), 25081u);
  ASSERT_EQ(ict().num_expressions(), kArkitChannels);
  for (std::size_t c = 0; c < kArkitChannels; ++c) EXPECT_EQ(ict().expression_names()[c], arkit_channel_names()[c]);
  std::map<HeadPart, int> count;
  for (HeadPart p : ict_head_parts()) ++count[p];
  for (std::size_t p = 0; p < kNumHeadParts; ++p) EXPECT_GT(count[static_cast<HeadPart>(p)], 50) << "part " << p;
  // Metres, the size of a head: eyes 6.2 cm apart where t2s-head-v1's eye joints are.
  const auto lm = [&] {
    std::vector<float> out(kNumLandmarks * 3);
    ict().landmarks68(ict().template_vertices().data(), out.data());
    return out;
  }();
  const float outer = std::abs(lm[36 * 3] - lm[45 * 3]);
  EXPECT_GT(outer, 0.08f);
  EXPECT_LT(outer, 0.11f);
}

// The preview's lighter faces (head/preview-mesh.h) over the same vertices: under half the
// triangles, every part still drawn, and the same open edges as the full mesh (the lips' and
// eyelids' rims kept; no crack where two simplified groups meet, which would open new edges).
TEST(IctHead, PreviewFacesAreUnderHalfAndKeepEveryOpenEdge) {
  const auto& full = ict().faces();
  const auto& lite = ict().preview_faces();
  EXPECT_LT(lite.size(), full.size() / 2);
  EXPECT_GT(lite.size(), full.size() / 4);
  using Edge = std::pair<int, int>;
  auto open_edges = [](const std::vector<std::array<int, 3>>& faces) {
    std::map<Edge, int> uses;
    for (const auto& f : faces) {
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(f[k], f[(k + 1) % 3])];
    }
    std::set<Edge> open;
    for (const auto& [e, n] : uses) {
      if (n == 1) open.insert(e);
    }
    return open;
  };
  const auto open_full = open_edges(full), open_lite = open_edges(lite);
  EXPECT_GT(open_full.size(), 100u);
  std::size_t lost = 0, gained = 0;
  for (const auto& e : open_full) lost += !open_lite.count(e);
  for (const auto& e : open_lite) gained += !open_full.count(e);
  EXPECT_EQ(lost, 0u) << "open edges of the mesh the preview lost";
  EXPECT_EQ(gained, 0u) << "cracks: open edges only the preview has";
  std::map<HeadPart, int> count;
  for (const auto& f : lite) ++count[ict_head_parts()[static_cast<std::size_t>(f[0])]];
  for (std::size_t p = 0; p < kNumHeadParts; ++p) EXPECT_GT(count[static_cast<HeadPart>(p)], 100) << "part " << p;
}

TEST(IctHead, JawOpenOpensTheLipsAndTheNeckTurnsTheHeadRigidly) {
  const HeadPose rest;
  const auto closed = pose_vertices(rest);
  const auto open = pose_vertices(rest, {{"jawOpen", 1.0f}});
  std::vector<float> a(kNumLandmarks * 3), b(kNumLandmarks * 3);
  ict().landmarks68(closed.data(), a.data());
  ict().landmarks68(open.data(), b.data());
  const float gap_closed = a[62 * 3 + 1] - a[66 * 3 + 1], gap_open = b[62 * 3 + 1] - b[66 * 3 + 1];
  EXPECT_LT(std::abs(gap_closed), 0.004f);
  EXPECT_GT(gap_open, 0.015f) << "inner lips 62/66 at jawOpen = 1";

  HeadPose turned;
  turned.neck = {0.0f, 0.5f, 0.0f};
  const auto t = pose_vertices(turned);
  // Above the neck blend the head turns as one body: distances between the eye corners and the
  // nose tip keep their lengths.
  std::vector<float> c(kNumLandmarks * 3);
  ict().landmarks68(t.data(), c.data());
  auto dist = [](const std::vector<float>& p, int i, int j) {
    return std::hypot(p[i * 3] - p[j * 3], p[i * 3 + 1] - p[j * 3 + 1], p[i * 3 + 2] - p[j * 3 + 2]);
  };
  EXPECT_NEAR(dist(c, 36, 45), dist(a, 36, 45), 1e-5);
  EXPECT_NEAR(dist(c, 30, 45), dist(a, 30, 45), 1e-5);
  EXPECT_GT(std::abs(c[30 * 3] - a[30 * 3]), 0.02f) << "the nose tip moves sideways when the head turns";
}

// The scan has no eyebrows of its own; they are painted on its skin (ict-head.cpp) so that brow
// motion shows: dark vertices over each eye, under the brow landmarks' line, on both sides alike,
// and carried up by a brow raise.
TEST(IctHead, PaintedBrowsSitOverTheEyesAndRiseWithABrowRaise) {
  const auto& colors = ict().vertex_colors();
  const auto& parts = ict_head_parts();
  std::vector<float> lm(kNumLandmarks * 3);
  ict().landmarks68(ict().template_vertices().data(), lm.data());
  const float brow_y = lm[24 * 3 + 1], eye_y = lm[44 * 3 + 1];  // mid-brow, the upper lid over the pupil
  const auto& v = ict().template_vertices();
  std::vector<std::size_t> brow;
  int left = 0, right = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] != HeadPart::kSkin || colors[i * 3] > 0.3f) continue;  // skin is 0.66 in red
    if (v[i * 3 + 2] < 0.03f) continue;                                 // the face, not the ears or scalp
    brow.push_back(i);
    EXPECT_GT(v[i * 3 + 1], eye_y + 0.008f) << "vertex " << i << " is above the eye";
    EXPECT_LT(v[i * 3 + 1], brow_y + 0.012f) << "vertex " << i << " is at the brow";
    EXPECT_LT(std::abs(v[i * 3]), 0.066f);
    (v[i * 3] > 0 ? left : right) += 1;
  }
  ASSERT_GT(brow.size(), 60u);  // 98 at 2026-12-25
  EXPECT_LT(std::abs(left - right), static_cast<int>(brow.size()) / 10) << left << " / " << right;
  const auto rest = pose_vertices(HeadPose{});
  const auto raised = pose_vertices(HeadPose{}, {{"browInnerUp", 1.0f}, {"browOuterUpLeft", 1.0f}, {"browOuterUpRight", 1.0f}});
  double rise = 0.0;
  for (std::size_t i : brow) rise += raised[i * 3 + 1] - rest[i * 3 + 1];
  EXPECT_GT(rise / static_cast<double>(brow.size()), 0.002) << "the painted brows rise with the skin";
}

TEST(IctHead, AMotionMadeForTheBuiltInHeadDrivesItByName) {
  const auto builtin = make_builtin_head();
  MotionSequence m = MotionSequence::zeros(3, builtin->num_expressions(), 30.0f, std::string(kBuiltinHeadId));
  m.expression_names = builtin->expression_names();
  const int smile = m.expression_index("mouthSmileLeft"), blink = m.expression_index("eyeBlinkRight");
  ASSERT_GE(smile, 0);
  ASSERT_GE(blink, 0);
  m.expression[1 * m.num_expressions + smile] = 0.6f;
  m.expression[2 * m.num_expressions + blink] = -0.3f;  // below rest: the eye widens
  m.jaw_pose[1 * 3] = 0.5f * kJawOpenRadians;
  m.jaw_pose[2 * 3] = 2.0f * kJawOpenRadians;  // past ARKit's range
  m.neck_pose[1 * 3 + 1] = 0.2f;

  const ShownMotion shown = show_motion(m, "");
  EXPECT_EQ(shown.head->id(), std::string(kIctHeadId));
  const MotionSequence& d = shown.motion;
  ASSERT_EQ(d.num_expressions, kArkitChannels);
  EXPECT_EQ(d.head_model, std::string(kIctHeadId));
  auto at = [&](std::size_t t, const char* name) { return d.expression[t * d.num_expressions + static_cast<std::size_t>(d.expression_index(name))]; };
  EXPECT_FLOAT_EQ(at(1, "mouthSmileLeft"), 0.6f);
  EXPECT_NEAR(at(1, "jawOpen"), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(at(2, "jawOpen"), 1.0f);
  EXPECT_FLOAT_EQ(at(2, "eyeBlinkRight"), 0.0f);
  EXPECT_NEAR(at(2, "eyeWideRight"), 0.3f, 1e-6f);
  EXPECT_FLOAT_EQ(at(0, "tongueOut"), 0.0f);
  for (float j : d.jaw_pose) EXPECT_EQ(j, 0.0f) << "the ICT head opens its jaw by jawOpen";
  EXPECT_EQ(d.neck_pose, m.neck_pose);
  // The same reading as Live Link's columns.
  const ArkitWeights w = arkit_weights(m, *builtin);
  EXPECT_FALSE(w.driven[static_cast<std::size_t>(*arkit_channel("tongueOut"))]);
  EXPECT_TRUE(w.driven[static_cast<std::size_t>(*arkit_channel("jawOpen"))]);
  for (std::size_t t = 0; t < 3; ++t) {
    for (std::size_t c = 0; c < kArkitChannels; ++c) {
      EXPECT_FLOAT_EQ(w.weight(t, c), d.expression[t * kArkitChannels + c]) << arkit_channel_names()[c];
    }
  }
  // The built-in head itself: the motion as it is.
  EXPECT_EQ(show_motion(m, std::string(kBuiltinHeadId)).motion.expression, m.expression);
}

TEST(ArkitWeights, NamesMatchWithoutCaseSeparatorsOrSideSpelling) {
  for (const char* name : {"jawOpen", "JawOpen", "jaw_open", "JAW-OPEN"}) EXPECT_EQ(arkit_channel(name), arkit_channel("jawOpen")) << name;
  for (const char* name : {"mouthSmile_L", "mouthSmileLeft", "MouthSmileLeft", "mouth_smile_l"}) {
    ASSERT_TRUE(arkit_channel(name)) << name;
    EXPECT_EQ(arkit_channel_names()[*arkit_channel(name)], "mouthSmileLeft") << name;
  }
  EXPECT_EQ(arkit_channel_names()[*arkit_channel("eyeBlink_R")], "eyeBlinkRight");
  EXPECT_FALSE(arkit_channel("mouthSmile"));
  EXPECT_FALSE(arkit_channel("A"));
}

// A copy of the shipped head file with `edit` applied to its bytes.
std::string edited(const std::function<void(std::string&)>& edit) {
  std::ifstream in(head_file(), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  edit(bytes);
  const auto p = test::scratch_dir("ict-head-file") / "edited.t2shead";
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

std::string error_of(const std::string& path) {
  try {
    read_head_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IctHead, ABadHeadFileIsAnInputErrorNamingTheProblem) {
  EXPECT_NE(error_of(edited([](std::string& b) { b[0] = 'X'; })).find("no T2SHEAD1 magic"), std::string::npos);
  EXPECT_NE(error_of(edited([](std::string& b) { b.resize(b.size() / 2); })).find("runs past the end"), std::string::npos);
  EXPECT_NE(error_of(edited([](std::string& b) { b.resize(20); })).find("header claims"), std::string::npos);
  EXPECT_NE(error_of(edited([](std::string& b) { b[12] = '#'; })).find("not JSON"), std::string::npos);
  // A face naming a vertex past the end: the first face index set to 0xffffffff.
  const std::string msg = error_of(edited([](std::string& b) {
    std::uint32_t n;
    std::memcpy(&n, b.data() + 8, 4);
    const auto h = nlohmann::json::parse(b.substr(12, n));
    for (const auto& a : h["arrays"]) {
      if (a["name"] == "faces") std::memset(&b[12 + n + a["offset"].get<std::size_t>()], 0xff, 4);
    }
  }));
  EXPECT_NE(msg.find("face 0 names vertex"), std::string::npos) << msg;
}

}  // namespace
}  // namespace t2s
