// The glb read back: container, accessors, skeleton, animation, and glTF's skinning arithmetic
// against HeadModel::vertices() for the built-in head and a FLAME-like head.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "export-fixtures.h"
#include "glb-reader.h"
#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/export/gltf-export.h"
#include "think2sing/head/builtin-head.h"

namespace t2s {
namespace {

using test::Glb;

Glb export_and_parse(const MotionSequence& motion, const HeadModel& head, const std::string& name) {
  const auto path = test::scratch_dir(name) / "motion.glb";
  write_glb(path, motion, head);
  return test::parse_glb(test::read_file(path));
}

// Largest distance (metres) between glTF's skinning at keyframe `t` and HeadModel::vertices().
double skinning_error(const Glb& g, const MotionSequence& motion, const HeadModel& head, std::size_t t) {
  const auto skinned = test::glb_skinned_vertices(g, t);
  std::vector<float> ref(head.num_vertices() * 3);
  head.vertices(HeadModel::frame_pose(motion, t, {}), motion.expression.data() + t * motion.num_expressions,
                motion.num_expressions, nullptr, 0, ref.data());
  EXPECT_EQ(skinned.size(), ref.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < head.num_vertices(); ++i) {
    const double dx = skinned[i * 3] - ref[i * 3], dy = skinned[i * 3 + 1] - ref[i * 3 + 1], dz = skinned[i * 3 + 2] - ref[i * 3 + 2];
    worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return worst;
}

TEST(GltfExport, ContainerAccessorsAndAnimation) {
  const auto head = make_builtin_head();
  const MotionSequence motion = test::singing_motion(1.5, 30.0f);
  const std::size_t frames = motion.frames(), v = head->num_vertices(), e = head->num_expressions();
  const Glb g = export_and_parse(motion, *head, "glb-structure");
  EXPECT_EQ(g.version, 2u);
  const auto& j = g.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  ASSERT_EQ(j["buffers"].size(), 1u);
  EXPECT_EQ(j["buffers"][0]["byteLength"].get<std::size_t>(), g.bin.size());
  for (const auto& bv : j["bufferViews"]) EXPECT_EQ(bv["byteOffset"].get<std::size_t>() % 4, 0u);

  // Mesh: positions with exact bounds, unit normals, colours, indices = the faces.
  const auto& prim = j["meshes"][0]["primitives"][0];
  const auto& attrs = prim["attributes"];
  for (const char* a : {"POSITION", "NORMAL", "COLOR_0", "JOINTS_0", "WEIGHTS_0"}) {
    ASSERT_TRUE(attrs.contains(a)) << a;
    EXPECT_EQ(j["accessors"][attrs[a].get<int>()]["count"], v) << a;
  }
  const auto& pos_acc = j["accessors"][attrs["POSITION"].get<int>()];
  const auto pos = test::glb_accessor(g, attrs["POSITION"]);
  for (int c = 0; c < 3; ++c) {
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t i = 0; i < v; ++i) {
      lo = std::min(lo, head->template_vertices()[i * 3 + c]);
      hi = std::max(hi, head->template_vertices()[i * 3 + c]);
      EXPECT_EQ(pos[i * 3 + c], head->template_vertices()[i * 3 + c]);
    }
    EXPECT_EQ(pos_acc["min"][c].get<float>(), lo);
    EXPECT_EQ(pos_acc["max"][c].get<float>(), hi);
  }
  const auto normals = test::glb_accessor(g, attrs["NORMAL"]);
  for (std::size_t i = 0; i < v; ++i) {
    const double n = std::hypot(normals[i * 3], normals[i * 3 + 1], normals[i * 3 + 2]);
    ASSERT_NEAR(n, 1.0, 1e-5) << "vertex " << i;
  }
  const auto idx = test::glb_accessor(g, prim["indices"]);
  ASSERT_EQ(idx.size(), head->faces().size() * 3);
  for (std::size_t f = 0; f < head->faces().size(); ++f) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(idx[f * 3 + c], head->faces()[f][c]);
  }

  // Skin: weights sum to 1, joints of non-zero weight distinct, unused slots joint 0.
  const auto jw = test::glb_accessor(g, attrs["JOINTS_0"]), ww = test::glb_accessor(g, attrs["WEIGHTS_0"]);
  for (std::size_t i = 0; i < v; ++i) {
    float sum = 0.0f;
    std::set<double> distinct;
    int used = 0;
    for (int k = 0; k < 4; ++k) {
      sum += static_cast<float>(ww[i * 4 + k]);
      ASSERT_LT(jw[i * 4 + k], kNumJoints);
      if (ww[i * 4 + k] > 0.0) {
        distinct.insert(jw[i * 4 + k]);
        ++used;
      } else {
        ASSERT_EQ(jw[i * 4 + k], 0.0);
      }
    }
    ASSERT_NEAR(sum, 1.0f, 1e-6f);
    ASSERT_EQ(distinct.size(), static_cast<std::size_t>(used));
  }
  ASSERT_EQ(j["skins"].size(), 1u);
  EXPECT_EQ(j["skins"][0]["joints"].size(), kNumJoints);
  const std::vector<std::string> names = {"root", "neck", "jaw", "eye_left", "eye_right"};
  const std::array<int, kNumJoints> parents{-1, 0, 1, 1, 1};
  for (std::size_t k = 0; k < kNumJoints; ++k) {
    const int node = j["skins"][0]["joints"][k];
    EXPECT_EQ(j["nodes"][node]["name"], names[k]);
    // The node's parent is the joint's parent in the head's kinematic tree.
    int found = -1;
    for (std::size_t n = 0; n < j["nodes"].size(); ++n) {
      for (int c : j["nodes"][n].value("children", std::vector<int>{})) {
        if (c == node) found = static_cast<int>(n);
      }
    }
    EXPECT_EQ(found, parents[k] < 0 ? -1 : j["skins"][0]["joints"][parents[k]].get<int>()) << names[k];
  }

  // Morph targets: one per expression, named in extras.targetNames.
  ASSERT_EQ(prim["targets"].size(), e);
  EXPECT_EQ(j["meshes"][0]["extras"]["targetNames"].get<std::vector<std::string>>(), head->expression_names());
  const int smile = test::expression_index(*head, "mouthSmileLeft");
  const auto smile_delta = test::glb_accessor(g, prim["targets"][smile]["POSITION"]);
  for (std::size_t i = 0; i < v * 3; ++i) {
    ASSERT_EQ(static_cast<float>(smile_delta[i]), head->data().exprdirs[i * e + static_cast<std::size_t>(smile)]);
  }

  // Animation: times frame / fps; weights [T * E]; unit quaternions for root, neck, jaw.
  ASSERT_EQ(j["animations"].size(), 1u);
  const auto& anim = j["animations"][0];
  std::set<std::string> paths;
  for (const auto& ch : anim["channels"]) {
    const auto& s = anim["samplers"][ch["sampler"].get<int>()];
    EXPECT_EQ(s["interpolation"], "LINEAR");
    const auto& in = j["accessors"][s["input"].get<int>()];
    EXPECT_EQ(in["count"], frames);
    EXPECT_FLOAT_EQ(in["max"][0].get<float>(), static_cast<float>(frames - 1) / 30.0f);
    const auto out = test::glb_accessor(g, s["output"]);
    const std::string path = ch["target"]["path"];
    paths.insert(path + ":" + j["nodes"][ch["target"]["node"].get<int>()]["name"].get<std::string>());
    if (path == "weights") {
      ASSERT_EQ(out.size(), frames * e);
      for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(static_cast<float>(out[k]), motion.expression[k]);
    } else if (path == "rotation") {
      ASSERT_EQ(out.size(), frames * 4);
      for (std::size_t t = 0; t < frames; ++t) {
        ASSERT_NEAR(std::hypot(std::hypot(out[t * 4], out[t * 4 + 1]), std::hypot(out[t * 4 + 2], out[t * 4 + 3])), 1.0, 1e-6);
      }
    }
  }
  EXPECT_EQ(paths, (std::set<std::string>{"weights:head", "rotation:root", "rotation:neck", "rotation:jaw"}));
  // The jaw's quaternion is the jaw pose: angle 2 acos(w) about x.
  for (const auto& ch : anim["channels"]) {
    if (ch["target"]["path"] != "rotation" || j["nodes"][ch["target"]["node"].get<int>()]["name"] != "jaw") continue;
    const auto q = test::glb_accessor(g, anim["samplers"][ch["sampler"].get<int>()]["output"]);
    for (std::size_t t = 0; t < frames; ++t) EXPECT_NEAR(2.0 * std::asin(q[t * 4]), motion.jaw_pose[t * 3], 1e-5);
  }
}

TEST(GltfExport, SkinningReproducesTheBuiltinHead) {
  const auto head = make_builtin_head();
  const MotionSequence motion = test::singing_motion(2.0, 30.0f);
  const Glb g = export_and_parse(motion, *head, "glb-skinning");
  double worst = 0.0;
  for (std::size_t t : {0, 7, 10, 23, 41, 59}) worst = std::max(worst, skinning_error(g, motion, *head, t));
  RecordProperty("max_skinning_error_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 2e-6) << "max error " << worst * 1e3 << " mm";
  EXPECT_EQ(max_pose_corrective_offset(motion, *head), 0.0f);  // t2s-head-v1 has no pose correctives
}

TEST(GltfExport, FlameLikeHeadAnimatesJointTranslationsAndBoundsPoseCorrectives) {
  const MotionSequence motion = [] {
    MotionSequence m = test::singing_motion(1.0, 25.0f);
    m.expression_names.clear();
    m.head_model = "flame:synthetic";
    return m;
  }();
  // Without pose correctives the skinning is exact, joints moving with psi included.
  const LinearHeadModel flame(test::flame_like_data(false));
  const Glb g = export_and_parse(motion, flame, "glb-flame");
  const auto& names = g.json["meshes"][0]["extras"]["targetNames"];
  ASSERT_EQ(names.size(), flame.num_expressions());
  EXPECT_EQ(names[0], "exp_000");
  EXPECT_EQ(names[41], "exp_041");
  EXPECT_FALSE(g.json["meshes"][0]["primitives"][0]["attributes"].contains("COLOR_0"));
  int translations = 0;
  for (const auto& ch : g.json["animations"][0]["channels"]) translations += ch["target"]["path"] == "translation";
  EXPECT_EQ(translations, static_cast<int>(kNumJoints));
  double worst = 0.0;
  for (std::size_t t : {0, 5, 12, 24}) worst = std::max(worst, skinning_error(g, motion, flame, t));
  EXPECT_LT(worst, 2e-6) << "max error " << worst * 1e3 << " mm";

  // With pose correctives: the difference is what B_P adds, never more than the bound.
  const LinearHeadModel flame_bp(test::flame_like_data(true));
  const Glb gb = export_and_parse(motion, flame_bp, "glb-flame-bp");
  const double bound = max_pose_corrective_offset(motion, flame_bp);
  double err = 0.0;
  for (std::size_t t = 0; t < motion.frames(); ++t) err = std::max(err, skinning_error(gb, motion, flame_bp, t));
  RecordProperty("pose_corrective_error_mm", std::to_string(err * 1e3));
  EXPECT_GT(err, 1e-4);
  EXPECT_LE(err, bound + 1e-6);
  EXPECT_GT(err, 0.5 * bound);  // the bound is not loose
}

TEST(GltfExport, RefusesMotionsOfAnotherHead) {
  const auto head = make_builtin_head();
  const auto dir = test::scratch_dir("glb-refuse");
  MotionSequence too_many = MotionSequence::zeros(3, head->num_expressions() + 1, 30.0f, "t2s-head-v1");
  EXPECT_THROW(write_glb(dir / "a.glb", too_many, *head), UserError);
  MotionSequence renamed = test::singing_motion(0.2, 30.0f);
  renamed.expression_names[3] = "exp_003";
  try {
    write_glb(dir / "b.glb", renamed, *head);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("another head"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // nothing half-written
}

TEST(GltfExport, FewerCoefficientsThanTheHeadAndNoFrames) {
  const auto head = make_builtin_head();
  MotionSequence m = test::singing_motion(0.5, 30.0f);
  // Keep the first 10 coefficients: 10 targets.
  MotionSequence few = MotionSequence::zeros(m.frames(), 10, m.fps, m.head_model);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    for (std::size_t k = 0; k < 10; ++k) few.expression[t * 10 + k] = m.expression[t * m.num_expressions + k];
  }
  few.jaw_pose = m.jaw_pose;
  const Glb g = export_and_parse(few, *head, "glb-few");
  EXPECT_EQ(g.json["meshes"][0]["primitives"][0]["targets"].size(), 10u);
  EXPECT_LT(skinning_error(g, few, *head, 7), 2e-6);

  const Glb empty = export_and_parse(MotionSequence::zeros(0, 0, 30.0f, "t2s-head-v1"), *head, "glb-empty");
  EXPECT_FALSE(empty.json.contains("animations"));
  EXPECT_FALSE(empty.json["meshes"][0]["primitives"][0].contains("targets"));
}

}  // namespace
}  // namespace t2s
