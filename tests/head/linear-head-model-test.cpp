// Linear blend skinning on a tiny hand-made model, the FLAME .npz loader, and sequence evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/head/flame-loader.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/io/npz.h"

namespace t2s {
namespace {

// Six vertices: joints 0-4 sit on vertices 0-4 (J_regressor = identity), vertex 5 is skinned to
// the jaw, vertex 4 half to the neck and half to the right eye.
LinearHeadModelData tiny_model() {
  LinearHeadModelData d;
  d.id = "tiny";
  d.num_vertices = 6;
  d.v_template = {0.0f, -0.1f, 0.0f,   0.0f, -0.05f, 0.0f,  0.0f, 0.0f, 0.0f,
                  0.03f, 0.03f, 0.05f, -0.03f, 0.03f, 0.05f, 0.0f, -0.05f, 0.08f};
  d.num_shape = 1;
  d.shapedirs.assign(6 * 3, 0.0f);
  d.shapedirs[2 * 3 + 1] = 0.01f;  // shape 0 lifts the jaw joint's vertex
  d.num_expression = 1;
  d.exprdirs.assign(6 * 3, 0.0f);
  d.exprdirs[5 * 3 + 2] = 0.02f;   // expression 0 pushes vertex 5 forward
  d.j_regressor.assign(5 * 6, 0.0f);
  for (int j = 0; j < 5; ++j) d.j_regressor[static_cast<std::size_t>(j) * 6 + j] = 1.0f;
  d.weights.assign(6 * 5, 0.0f);
  for (int j = 0; j < 4; ++j) d.weights[static_cast<std::size_t>(j) * 5 + j] = 1.0f;
  d.weights[4 * 5 + 1] = 0.5f;
  d.weights[4 * 5 + 4] = 0.5f;
  d.weights[5 * 5 + 2] = 1.0f;
  d.faces = {{0, 1, 5}, {1, 2, 5}, {2, 3, 4}};
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    d.landmarks.face[l] = static_cast<int>(l % 3);
    d.landmarks.barycentric[l] = {0.2f, 0.3f, 0.5f};
  }
  return d;
}

std::array<float, 3> rotate(const std::array<float, 9>& r, const std::array<float, 3>& v) {
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

std::vector<float> eval(const LinearHeadModel& m, const HeadPose& pose, std::vector<float> psi = {}, std::vector<float> beta = {}) {
  std::vector<float> out(m.num_vertices() * 3);
  m.vertices(pose, psi.data(), psi.size(), beta.data(), beta.size(), out.data());
  return out;
}

TEST(Rodrigues, MatchesClosedForm) {
  const auto r = rodrigues({0.0f, 0.0f, 0.5f});
  EXPECT_NEAR(r[0], std::cos(0.5f), 1e-6f);
  EXPECT_NEAR(r[1], -std::sin(0.5f), 1e-6f);
  EXPECT_NEAR(r[3], std::sin(0.5f), 1e-6f);
  EXPECT_NEAR(r[8], 1.0f, 1e-6f);
  const auto id = rodrigues({0.0f, 0.0f, 0.0f});
  for (int i = 0; i < 9; ++i) EXPECT_FLOAT_EQ(id[i], i % 4 == 0 ? 1.0f : 0.0f);
}

TEST(LinearBlendSkinning, JawRotationRotatesItsVerticesExactly) {
  const LinearHeadModel m(tiny_model());
  const auto rest = eval(m, {});
  for (int i = 0; i < 18; ++i) EXPECT_NEAR(rest[i], m.template_vertices()[i], 1e-7f);
  HeadPose pose;
  pose.jaw = {0.4f, 0.0f, 0.0f};
  const auto v = eval(m, pose);
  const auto r = rodrigues(pose.jaw);
  const auto& t = m.template_vertices();
  const auto d = rotate(r, {t[15] - t[6], t[16] - t[7], t[17] - t[8]});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[15 + c], t[6 + c] + d[c], 1e-6f);
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(v[i], t[i], 1e-7f);  // the jaw moves nothing else
}

TEST(LinearBlendSkinning, ChainsAlongTheKinematicTree) {
  const LinearHeadModel m(tiny_model());
  HeadPose pose;
  pose.neck = {0.0f, 0.3f, 0.0f};
  pose.jaw = {0.2f, 0.0f, 0.0f};
  pose.eyes = {0.0f, 0.0f, 0.0f, 0.0f, 0.25f, 0.0f};
  const auto v = eval(m, pose);
  const auto& t = m.template_vertices();
  const auto rn = rodrigues(pose.neck), rj = rodrigues(pose.jaw);
  // Jaw vertex: neck rotation about J1 applied to (jaw rotation about J2).
  const auto local = rotate(rj, {t[15] - t[6], t[16] - t[7], t[17] - t[8]});
  const auto world = rotate(rn, {t[6] - t[3] + local[0], t[7] - t[4] + local[1], t[8] - t[5] + local[2]});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[15 + c], t[3 + c] + world[c], 1e-6f);
  // Vertex 4: the average of the neck's and the right eye's transforms (the eye sits on vertex 4).
  const auto by_neck = rotate(rn, {t[12] - t[3], t[13] - t[4], t[14] - t[5]});
  for (int c = 0; c < 3; ++c) {
    const float neck = t[3 + c] + by_neck[c];
    EXPECT_NEAR(v[12 + c], 0.5f * neck + 0.5f * neck, 1e-6f);  // the eye's own rotation fixes its centre
  }
  // The root is not rotated: vertex 0 stays.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[c], t[c], 1e-7f);
}

TEST(LinearBlendSkinning, ShapeExpressionAndPoseCorrectives) {
  auto d = tiny_model();
  d.posedirs.assign(6 * 3 * kNumPoseFeatures, 0.0f);
  // Vertex 5, y: +0.1 per unit of the jaw's (R - I)[2][1] (feature (2-1)*9 + 2*3 + 1 = 16).
  d.posedirs[(5 * 3 + 1) * kNumPoseFeatures + 16] = 0.1f;
  const LinearHeadModel m(d);
  // Expression moves vertex 5; shape moves the jaw joint with vertex 2 (joints follow v_shaped).
  const auto e = eval(m, {}, {1.0f});
  EXPECT_NEAR(e[17], 0.08f + 0.02f, 1e-7f);
  const auto j = m.joints(nullptr, 0, std::vector<float>{1.0f}.data(), 1);
  EXPECT_NEAR(j[2 * 3 + 1], 0.01f, 1e-7f);
  HeadPose pose;
  pose.jaw = {0.3f, 0.0f, 0.0f};
  const auto v = eval(m, pose, {1.0f}, {1.0f});
  const auto r = rodrigues(pose.jaw);
  const auto& t = m.template_vertices();
  // v_posed = T + E + P (R - I); then rotated about the shaped jaw joint (0, 0.01, 0).
  const std::array<float, 3> posed{t[15], t[16] + 0.1f * r[7], t[17] + 0.02f};
  const std::array<float, 3> joint{0.0f, 0.01f, 0.0f};
  const auto d5 = rotate(r, {posed[0] - joint[0], posed[1] - joint[1], posed[2] - joint[2]});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[15 + c], joint[c] + d5[c], 1e-6f);
}

TEST(LinearBlendSkinning, RejectsTooManyCoefficients) {
  const LinearHeadModel m(tiny_model());
  std::vector<float> psi(3, 0.0f), out(18);
  EXPECT_THROW(m.vertices({}, psi.data(), psi.size(), nullptr, 0, out.data()), UserError);
  auto bad = tiny_model();
  bad.weights.pop_back();
  EXPECT_THROW(LinearHeadModel{bad}, InternalError);
}

TEST(Landmarks, BarycentricOnFaces) {
  const LinearHeadModel m(tiny_model());
  std::vector<float> lm(kNumLandmarks * 3);
  m.landmarks68(m.template_vertices().data(), lm.data());
  const auto& t = m.template_vertices();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lm[c], 0.2f * t[c] + 0.3f * t[3 + c] + 0.5f * t[15 + c], 1e-7f);
}

// ---- FLAME .npz ----

NpyArray npy_uint32(std::vector<std::size_t> shape, const std::vector<std::uint32_t>& values) {
  NpyArray a;
  a.kind = NpyKind::kUInt;
  a.itemsize = 4;
  a.shape = std::move(shape);
  a.data.resize(values.size() * 4);
  std::memcpy(a.data.data(), values.data(), a.data.size());  // little-endian host
  return a;
}

// A tiny model in exactly the layout of docs/HEAD.md: shapedirs packs 300 shape + 2 expression
// columns, posedirs in the pickle's [V, 3, 36] or smplx's [36, V * 3], kintree root = uint32 -1.
std::map<std::string, NpyArray> flame_arrays(const LinearHeadModelData& d, bool smplx_posedirs) {
  const std::size_t v = d.num_vertices, k = 302;
  std::vector<float> shapedirs(v * 3 * k, 0.0f), posedirs(v * 3 * kNumPoseFeatures, 0.0f);
  shapedirs[(5 * 3 + 2) * k + 300] = 0.02f;  // expression 0
  shapedirs[(2 * 3 + 1) * k + 0] = 0.01f;    // shape 0
  posedirs[(5 * 3 + 1) * kNumPoseFeatures + 16] = 0.1f;
  std::map<std::string, NpyArray> a;
  a["v_template"] = npy_float32({v, 3}, d.v_template);
  a["shapedirs"] = npy_float32({v, 3, k}, shapedirs);
  if (smplx_posedirs) {
    std::vector<float> t(posedirs.size());
    for (std::size_t f = 0; f < kNumPoseFeatures; ++f) {
      for (std::size_t r = 0; r < v * 3; ++r) t[f * v * 3 + r] = posedirs[r * kNumPoseFeatures + f];
    }
    a["posedirs"] = npy_float32({kNumPoseFeatures, v * 3}, t);
  } else {
    a["posedirs"] = npy_float32({v, 3, kNumPoseFeatures}, posedirs);
  }
  a["J_regressor"] = npy_float32({5, v}, d.j_regressor);
  a["weights"] = npy_float32({v, 5}, d.weights);
  a["kintree_table"] = npy_uint32({2, 5}, {4294967295u, 0, 1, 1, 1, 0, 1, 2, 3, 4});
  std::vector<std::uint32_t> f;
  for (const auto& tri : d.faces) f.insert(f.end(), tri.begin(), tri.end());
  a["f"] = npy_uint32({d.faces.size(), 3}, f);
  std::vector<std::uint32_t> lf(kNumLandmarks);
  std::vector<float> lb(kNumLandmarks * 3);
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    lf[l] = static_cast<std::uint32_t>(d.landmarks.face[l]);
    for (int c = 0; c < 3; ++c) lb[l * 3 + c] = d.landmarks.barycentric[l][c];
  }
  a["lmk_faces_idx"] = npy_uint32({kNumLandmarks}, lf);
  a["lmk_b_coords"] = npy_float32({kNumLandmarks, 3}, lb);
  a["mask_lips"] = npy_uint32({2}, {5, 2});
  return a;
}

TEST(FlameLoader, ReadsTheNpzLayout) {
  auto dir = test::scratch_dir("flame-npz");
  const auto tiny = tiny_model();
  for (bool smplx : {false, true}) {
    const auto path = dir / (smplx ? "flame-smplx.npz" : "flame.npz");
    write_npz(path, flame_arrays(tiny, smplx));
    const auto m = load_flame_model(path);
    EXPECT_EQ(m->id(), "flame:" + path.string());
    EXPECT_EQ(m->num_vertices(), 6u);
    EXPECT_EQ(m->num_shape(), 300u);
    EXPECT_EQ(m->num_expressions(), 2u);
    EXPECT_TRUE(m->expression_names().empty());
    EXPECT_EQ(m->region(HeadRegion::kLips), (std::vector<int>{2, 5}));
    // Same answer as the hand-built model with the same directions.
    auto ref = tiny;
    ref.posedirs.assign(6 * 3 * kNumPoseFeatures, 0.0f);
    ref.posedirs[(5 * 3 + 1) * kNumPoseFeatures + 16] = 0.1f;
    const LinearHeadModel expected(ref);
    HeadPose pose;
    pose.jaw = {0.3f, 0.05f, 0.0f};
    pose.neck = {0.1f, -0.2f, 0.05f};
    std::vector<float> psi{1.0f}, beta(300, 0.0f);
    beta[0] = 1.0f;
    std::vector<float> got(18), want(18);
    m->vertices(pose, psi.data(), 1, beta.data(), beta.size(), got.data());
    expected.vertices(pose, psi.data(), 1, beta.data(), 1, want.data());
    for (int i = 0; i < 18; ++i) EXPECT_NEAR(got[i], want[i], 1e-6f) << (smplx ? "smplx layout " : "pickle layout ") << i;
  }
  // Through the spec string, cached.
  const std::string spec = "flame:" + (dir / "flame.npz").string();
  EXPECT_EQ(load_head_model(spec).get(), load_head_model(spec).get());
}

TEST(FlameLoader, MalformedFilesNameTheKey) {
  auto dir = test::scratch_dir("flame-bad");
  const auto tiny = tiny_model();
  auto expect_error = [&](std::map<std::string, NpyArray> arrays, const std::string& key) {
    const auto path = dir / ("bad-" + key + ".npz");
    write_npz(path, arrays);
    try {
      load_flame_model(path);
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  };
  auto missing = flame_arrays(tiny, false);
  missing.erase("weights");
  expect_error(missing, "weights");
  auto wrong = flame_arrays(tiny, false);
  wrong["J_regressor"] = npy_float32({4, 6}, std::vector<float>(24, 0.0f));
  expect_error(wrong, "J_regressor");
  auto index = flame_arrays(tiny, false);
  index["f"] = npy_uint32({1, 3}, {0, 1, 9});
  expect_error(index, "f");
  auto no_lmk = flame_arrays(tiny, false);
  no_lmk.erase("lmk_b_coords");
  expect_error(no_lmk, "lmk_b_coords");
  EXPECT_THROW(load_head_model("flame:" + (dir / "does-not-exist.npz").string()), UserError);
  EXPECT_THROW(load_head_model("no-such-head"), UserError);
}

// ---- sequences ----

MotionSequence wavy_motion(std::size_t frames, std::size_t e) {
  auto m = MotionSequence::zeros(frames, e, 30.0f, "t2s-head-v1");
  for (std::size_t t = 0; t < frames; ++t) {
    const float s = static_cast<float>(t);
    for (std::size_t k = 0; k < e; ++k) m.expression[t * e + k] = 0.5f + 0.5f * std::sin(0.1f * s + static_cast<float>(k));
    m.jaw_pose[t * 3] = 0.15f + 0.15f * std::sin(0.2f * s);
    m.neck_pose[t * 3 + 1] = 0.3f * std::sin(0.05f * s);
    m.neck_pose[t * 3] = 0.1f * std::cos(0.07f * s);
    m.global_pose[t * 3 + 2] = 0.05f * std::sin(0.03f * s);
  }
  return m;
}

TEST(Sequence, MatchesFrameByFrameWithPosesZeroed) {
  const auto head = make_builtin_head();
  const auto motion = wavy_motion(150, head->num_expressions());  // several blocks, all workers
  const std::size_t v = head->num_vertices();
  const auto seq = head->sequence_vertices(motion, {.zero_global = false, .zero_neck = true});
  const auto lms = head->sequence_landmarks(motion, {.zero_global = false, .zero_neck = true});
  ASSERT_EQ(seq.size(), 150 * v * 3);
  ASSERT_EQ(lms.size(), 150 * kNumLandmarks * 3);
  std::vector<float> frame(v * 3), lm(kNumLandmarks * 3);
  for (std::size_t t : {0u, 1u, 63u, 64u, 100u, 149u}) {
    HeadPose pose;
    for (int c = 0; c < 3; ++c) {
      pose.jaw[c] = motion.jaw_pose[t * 3 + c];
      pose.global[c] = motion.global_pose[t * 3 + c];
    }
    head->vertices(pose, motion.expression.data() + t * motion.num_expressions, motion.num_expressions, nullptr, 0, frame.data());
    for (std::size_t i = 0; i < v * 3; ++i) ASSERT_NEAR(seq[t * v * 3 + i], frame[i], 2e-6f) << "frame " << t;
    head->landmarks68(frame.data(), lm.data());
    for (std::size_t i = 0; i < lm.size(); ++i) ASSERT_NEAR(lms[t * kNumLandmarks * 3 + i], lm[i], 2e-6f);
  }
  // The neck does move the head when not zeroed.
  const auto with_neck = head->sequence_vertices(motion, {}, 10, 11);
  ASSERT_EQ(with_neck.size(), v * 3);
  double diff = 0.0;
  for (std::size_t i = 0; i < v * 3; ++i) diff = std::max<double>(diff, std::abs(with_neck[i] - seq[10 * v * 3 + i]));
  EXPECT_GT(diff, 0.005);
  // Shorter expression vectors are zero-padded; longer ones refused.
  auto short_motion = wavy_motion(5, 3);
  EXPECT_EQ(head->sequence_vertices(short_motion, {}).size(), 5 * v * 3);
  auto long_motion = wavy_motion(5, head->num_expressions() + 1);
  EXPECT_THROW(head->sequence_vertices(long_motion, {}), UserError);
}

}  // namespace
}  // namespace t2s
