#include "think2sing/export/gltf-export.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "glb-builder.h"
#include "motion-head-check.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/export/mesh-normals.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/motion/arkit-range.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace {

using Json = GlbBuilder::Json;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr const char* kJointNames[kNumJoints] = {"root", "neck", "jaw", "eye_left", "eye_right"};
constexpr int kMeshNode = 0;  // node 0 is the skinned mesh; joint j is node 1 + j
constexpr std::size_t kMaxInfluences = 4;
// Joint positions that move by less than this with the expression are treated as fixed (metres).
constexpr double kJointMotionTolerance = 1e-7;
// Skin colour for heads without vertex colours (the rasterizer's uniform colour).
constexpr float kDefaultSkin[3] = {0.8f, 0.65f, 0.55f};

const LinearHeadModel& linear_head(const HeadModel& head) {
  const auto* linear = dynamic_cast<const LinearHeadModel*>(&head);
  if (!linear) throw InternalError("glb export: head '" + head.id() + "' is not a linear head model");
  return *linear;
}

Mat3 rotation(const std::array<float, 3>& axis_angle) {
  const auto r = rodrigues(axis_angle);
  Mat3 m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return m;
}

// Unit quaternion [x, y, z, w] of an axis-angle rotation.
std::array<double, 4> quaternion(const std::array<float, 3>& a) {
  const double theta = std::sqrt(double(a[0]) * a[0] + double(a[1]) * a[1] + double(a[2]) * a[2]);
  const double s = theta > 1e-12 ? std::sin(0.5 * theta) / theta : 0.5;
  return {a[0] * s, a[1] * s, a[2] * s, std::cos(0.5 * theta)};
}

// Morph target deltas [V * 3] as a sparse accessor when that is smaller, else dense.
int add_delta_accessor(GlbBuilder& glb, const std::vector<float>& delta, std::size_t v) {
  std::vector<std::uint32_t> indices;
  std::vector<float> values;
  for (std::size_t i = 0; i < v; ++i) {
    const float* d = delta.data() + i * 3;
    if (d[0] != 0.0f || d[1] != 0.0f || d[2] != 0.0f) {
      indices.push_back(static_cast<std::uint32_t>(i));
      values.insert(values.end(), d, d + 3);
    }
  }
  if (indices.empty()) {  // a sparse accessor needs one entry
    indices.push_back(0);
    values = {0.0f, 0.0f, 0.0f};
  }
  if (indices.size() * 16 < v * 12) return glb.add_sparse_float_accessor(v, "VEC3", indices, values);
  return glb.add_float_accessor(delta, "VEC3", GlbBuilder::kArrayBuffer, true);
}

// JOINTS_0 / WEIGHTS_0: the (at most) four largest LBS weights of each vertex, renormalised.
// Unused slots hold joint 0 with weight 0, as glTF-Validator asks. Returns the largest weight dropped.
float skin_attributes(const LinearHeadModelData& d, std::vector<std::uint8_t>& joints, std::vector<float>& weights) {
  const std::size_t v = d.num_vertices;
  joints.assign(v * kMaxInfluences, 0);
  weights.assign(v * kMaxInfluences, 0.0f);
  float dropped = 0.0f;
  for (std::size_t i = 0; i < v; ++i) {
    std::array<int, kNumJoints> order;
    std::iota(order.begin(), order.end(), 0);
    const float* w = d.weights.data() + i * kNumJoints;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w[a] > w[b]; });
    for (std::size_t k = kMaxInfluences; k < kNumJoints; ++k) dropped = std::max(dropped, w[order[k]]);
    float sum = 0.0f;
    for (std::size_t k = 0; k < kMaxInfluences; ++k) sum += std::max(0.0f, w[order[k]]);
    if (!(sum > 0.0f)) throw InternalError("head model '" + d.id + "': vertex " + std::to_string(i) + " has no skinning weight");
    float rest = 0.0f;
    for (std::size_t k = 0; k < kMaxInfluences; ++k) {
      const float x = std::max(0.0f, w[order[k]]) / sum;
      joints[i * kMaxInfluences + k] = x > 0.0f ? static_cast<std::uint8_t>(order[k]) : 0;
      weights[i * kMaxInfluences + k] = x;
      if (k > 0) rest += x;
    }
    weights[i * kMaxInfluences] = 1.0f - rest;  // sums to 1 in float, as validators check
  }
  return dropped;
}

// Per-frame local transforms of the five joint nodes.
struct JointTracks {
  std::vector<float> rotation[kNumJoints];     // [T * 4] quaternions, only root/neck/jaw animated
  std::vector<float> translation[kNumJoints];  // [T * 3], filled when the joints move with psi
  bool translations = false;
};

// The glTF skin multiplies each joint's world matrix W_j by its inverse bind matrix [I | -J0_j]
// (J0: rest joints). FLAME's LBS uses A_j = G_j [I | -J_j(psi)] with G_j the forward kinematics
// over the frame's joints J(psi). Equal when W_j = A_j [I | J0_j]; each node's local transform
// is then W_parent^-1 W_j: rotation R_j and translation G_parent^T (w_j - w_parent).
JointTracks joint_tracks(const MotionSequence& motion, const LinearHeadModel& head,
                         const std::array<float, kNumJoints * 3>& rest) {
  const auto& parents = head.data().parents;
  const std::size_t frames = motion.frames(), e = motion.num_expressions;
  JointTracks tracks;
  std::vector<std::array<float, kNumJoints * 3>> joints(frames);
  for (std::size_t t = 0; t < frames; ++t) {
    joints[t] = head.joints(motion.expression.data() + t * e, e, nullptr, 0);
    for (std::size_t k = 0; k < joints[t].size(); ++k) {
      if (std::abs(double(joints[t][k]) - rest[k]) > kJointMotionTolerance) tracks.translations = true;
    }
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (j <= 2) tracks.rotation[j].reserve(frames * 4);
    if (tracks.translations) tracks.translation[j].reserve(frames * 3);
  }
  std::array<double, 4> previous[3] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}};
  for (std::size_t t = 0; t < frames; ++t) {
    const HeadPose pose = HeadModel::frame_pose(motion, t, {});
    const std::array<float, 3> aa[3] = {pose.global, pose.neck, pose.jaw};
    for (std::size_t j = 0; j < 3; ++j) {
      auto q = quaternion(aa[j]);
      // Keep consecutive keys in one hemisphere so LINEAR (slerp) takes the short way.
      const double dot = q[0] * previous[j][0] + q[1] * previous[j][1] + q[2] * previous[j][2] + q[3] * previous[j][3];
      if (dot < 0.0) {
        for (auto& x : q) x = -x;
      }
      previous[j] = q;
      for (double x : q) tracks.rotation[j].push_back(static_cast<float>(x));
    }
    if (!tracks.translations) continue;
    std::array<Mat3, kNumJoints> r;
    r[0] = rotation(pose.global);
    r[1] = rotation(pose.neck);
    r[2] = rotation(pose.jaw);
    r[3] = rotation({pose.eyes[0], pose.eyes[1], pose.eyes[2]});
    r[4] = rotation({pose.eyes[3], pose.eyes[4], pose.eyes[5]});
    std::array<Mat3, kNumJoints> g;
    std::array<Vec3, kNumJoints> gt, w;
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      const Vec3 jt(joints[t][j * 3], joints[t][j * 3 + 1], joints[t][j * 3 + 2]);
      const Vec3 j0(rest[j * 3], rest[j * 3 + 1], rest[j * 3 + 2]);
      const int p = parents[j];
      if (p < 0) {
        g[j] = r[j];
        gt[j] = jt;
      } else {
        const Vec3 jp(joints[t][p * 3], joints[t][p * 3 + 1], joints[t][p * 3 + 2]);
        g[j] = g[p] * r[j];
        gt[j] = g[p] * (jt - jp) + gt[p];
      }
      w[j] = gt[j] - g[j] * (jt - j0);
      const Vec3 local = p < 0 ? w[j] : Vec3(g[p].transpose() * (w[j] - w[p]));
      for (int c = 0; c < 3; ++c) tracks.translation[j].push_back(static_cast<float>(local[c]));
    }
  }
  return tracks;
}

void add_mesh(GlbBuilder& glb, const MotionSequence& motion, const LinearHeadModel& head) {
  const auto& d = head.data();
  const std::size_t v = d.num_vertices, e = motion.num_expressions, ed = d.num_expression;
  Json attributes;
  attributes["POSITION"] = glb.add_float_accessor(d.v_template, "VEC3", GlbBuilder::kArrayBuffer, true);
  std::vector<float> normals(v * 3);
  vertex_normals(d.v_template.data(), v, d.faces, normals.data());
  attributes["NORMAL"] = glb.add_float_accessor(normals, "VEC3", GlbBuilder::kArrayBuffer, false);
  if (!d.vertex_colors.empty()) {
    attributes["COLOR_0"] = glb.add_float_accessor(d.vertex_colors, "VEC3", GlbBuilder::kArrayBuffer, false);
  }
  std::vector<std::uint8_t> joints;
  std::vector<float> weights;
  const float dropped = skin_attributes(d, joints, weights);
  if (dropped > 0.0f) log_debug("glb: skinning keeps 4 joints a vertex; largest weight dropped {:.4f}", dropped);
  attributes["JOINTS_0"] = glb.add_integer_accessor(joints.data(), v, GlbBuilder::kUnsignedByte, "VEC4", GlbBuilder::kArrayBuffer);
  attributes["WEIGHTS_0"] = glb.add_float_accessor(weights, "VEC4", GlbBuilder::kArrayBuffer, false);

  int indices;
  if (v < 65535) {  // 65535 is the primitive-restart value of 16-bit indices
    std::vector<std::uint16_t> idx;
    for (const auto& f : d.faces) for (int i : f) idx.push_back(static_cast<std::uint16_t>(i));
    indices = glb.add_integer_accessor(idx.data(), idx.size(), GlbBuilder::kUnsignedShort, "SCALAR",
                                       GlbBuilder::kElementArrayBuffer);
  } else {
    std::vector<std::uint32_t> idx;
    for (const auto& f : d.faces) for (int i : f) idx.push_back(static_cast<std::uint32_t>(i));
    indices = glb.add_integer_accessor(idx.data(), idx.size(), GlbBuilder::kUnsignedInt, "SCALAR",
                                       GlbBuilder::kElementArrayBuffer);
  }

  Json primitive = {{"attributes", attributes}, {"indices", indices}, {"material", 0}, {"mode", 4}};
  if (e > 0) {
    Json targets = Json::array();
    std::vector<float> delta(v * 3), shaped(v * 3), shaped_normals(v * 3), normal_delta(v * 3);
    for (std::size_t k = 0; k < e; ++k) {
      for (std::size_t i = 0; i < v * 3; ++i) {
        delta[i] = d.exprdirs[i * ed + k];
        shaped[i] = d.v_template[i] + delta[i];
      }
      // Normal deltas at weight 1, so that viewers that morph normals shade the expression.
      vertex_normals(shaped.data(), v, d.faces, shaped_normals.data());
      for (std::size_t i = 0; i < v * 3; ++i) normal_delta[i] = shaped_normals[i] - normals[i];
      targets.push_back({{"POSITION", add_delta_accessor(glb, delta, v)}, {"NORMAL", add_delta_accessor(glb, normal_delta, v)}});
    }
    primitive["targets"] = std::move(targets);
  }
  Json mesh = {{"name", "head"}, {"primitives", Json::array({primitive})}};
  if (e > 0) {
    mesh["weights"] = std::vector<float>(e, 0.0f);
    mesh["extras"] = {{"targetNames", expression_target_names(motion, head)}};
  }
  glb.json()["meshes"] = Json::array({mesh});

  Json pbr = {{"metallicFactor", 0.0}, {"roughnessFactor", 0.65}};
  if (d.vertex_colors.empty()) pbr["baseColorFactor"] = {kDefaultSkin[0], kDefaultSkin[1], kDefaultSkin[2], 1.0f};
  glb.json()["materials"] = Json::array({{{"name", "skin"}, {"pbrMetallicRoughness", pbr}}});
}

void add_skeleton(GlbBuilder& glb, const LinearHeadModel& head, const std::array<float, kNumJoints * 3>& rest) {
  const auto& parents = head.data().parents;
  Json nodes = Json::array({{{"name", "head"}, {"mesh", 0}, {"skin", 0}}});
  std::vector<float> inverse_bind(kNumJoints * 16, 0.0f);
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int p = parents[j];
    std::array<float, 3> translation;
    for (int c = 0; c < 3; ++c) translation[c] = rest[j * 3 + c] - (p < 0 ? 0.0f : rest[p * 3 + c]);
    Json node = {{"name", kJointNames[j]}, {"translation", translation}};
    Json children = Json::array();
    for (std::size_t c = 0; c < kNumJoints; ++c) {
      if (parents[c] == static_cast<int>(j)) children.push_back(1 + c);
    }
    if (!children.empty()) node["children"] = std::move(children);
    nodes.push_back(std::move(node));
    // Column-major translation(-J0_j).
    float* m = inverse_bind.data() + j * 16;
    m[0] = m[5] = m[10] = m[15] = 1.0f;
    for (int c = 0; c < 3; ++c) m[12 + c] = -rest[j * 3 + c];
  }
  Json joints = Json::array();
  for (std::size_t j = 0; j < kNumJoints; ++j) joints.push_back(1 + j);
  glb.json()["nodes"] = std::move(nodes);
  glb.json()["skins"] = Json::array(
      {{{"name", "flame"}, {"inverseBindMatrices", glb.add_float_accessor(inverse_bind, "MAT4", 0, false)},
        {"skeleton", 1}, {"joints", joints}}});
  glb.json()["scenes"] = Json::array({{{"name", "think2sing"}, {"nodes", {kMeshNode, 1}}}});
  glb.json()["scene"] = 0;
}

void add_animation(GlbBuilder& glb, const MotionSequence& motion, const LinearHeadModel& head,
                   const std::array<float, kNumJoints * 3>& rest) {
  const std::size_t frames = motion.frames();
  if (frames == 0) return;
  std::vector<float> times(frames);
  for (std::size_t t = 0; t < frames; ++t) times[t] = static_cast<float>(static_cast<double>(t) / motion.fps);
  const int input = glb.add_float_accessor(times, "SCALAR", 0, true);
  Json samplers = Json::array(), channels = Json::array();
  auto channel = [&](int output, int node, const char* path) {
    channels.push_back({{"sampler", samplers.size()}, {"target", {{"node", node}, {"path", path}}}});
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
  };
  if (motion.num_expressions > 0) {
    std::vector<float> weights = motion.expression;  // in ARKit's range, as livelink.csv writes them
    if (head.expression_names().size() >= motion.num_expressions)
      fold_to_arkit_range(weights.data(), frames, motion.num_expressions, head.expression_names());
    channel(glb.add_float_accessor(weights, "SCALAR", 0, false), kMeshNode, "weights");
  }
  const JointTracks tracks = joint_tracks(motion, head, rest);
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (!tracks.rotation[j].empty()) {
      channel(glb.add_float_accessor(tracks.rotation[j], "VEC4", 0, false), 1 + static_cast<int>(j), "rotation");
    }
    if (tracks.translations) {
      channel(glb.add_float_accessor(tracks.translation[j], "VEC3", 0, false), 1 + static_cast<int>(j), "translation");
    }
  }
  glb.json()["animations"] = Json::array({{{"name", "motion"}, {"samplers", samplers}, {"channels", channels}}});
}

}  // namespace

void write_glb(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head) {
  check_motion_for_head(motion, head);
  const LinearHeadModel& linear = linear_head(head);
  const auto rest = linear.joints(nullptr, 0, nullptr, 0);
  GlbBuilder glb;
  glb.json()["asset"]["extras"] = {{"head_model", head.id()}, {"fps", motion.fps}, {"frames", motion.frames()}};
  add_skeleton(glb, linear, rest);
  add_mesh(glb, motion, linear);
  add_animation(glb, motion, linear, rest);
  write_file_atomic(out, glb.finish());
  const float bp = max_pose_corrective_offset(motion, head);
  if (bp > 0.0f) {
    log_info("glb: pose-corrective blendshapes cannot be stored in glTF; vertices differ by up to {:.2f} mm", bp * 1e3f);
  }
}

float max_pose_corrective_offset(const MotionSequence& motion, const HeadModel& head) {
  const auto* linear = dynamic_cast<const LinearHeadModel*>(&head);
  if (!linear || linear->data().posedirs.empty()) return 0.0f;
  const auto& d = linear->data();
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMatrix> posedirs(d.posedirs.data(), d.num_vertices * 3, kNumPoseFeatures);
  constexpr std::size_t kBlock = 64;
  float worst = 0.0f;
  for (std::size_t b = 0; b < motion.frames(); b += kBlock) {
    const std::size_t n = std::min(kBlock, motion.frames() - b);
    Eigen::MatrixXf features(kNumPoseFeatures, n);
    for (std::size_t i = 0; i < n; ++i) {
      const HeadPose pose = HeadModel::frame_pose(motion, b + i, {});
      const std::array<float, 3> aa[4] = {pose.neck, pose.jaw, {pose.eyes[0], pose.eyes[1], pose.eyes[2]},
                                          {pose.eyes[3], pose.eyes[4], pose.eyes[5]}};
      for (std::size_t j = 0; j < 4; ++j) {
        const auto r = rodrigues(aa[j]);
        for (int k = 0; k < 9; ++k) features(j * 9 + k, i) = r[k] - (k % 4 == 0 ? 1.0f : 0.0f);
      }
    }
    const Eigen::MatrixXf offsets = posedirs * features;  // [V * 3, n]
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Map<const Eigen::Matrix<float, 3, Eigen::Dynamic>> o(offsets.col(i).data(), 3, d.num_vertices);
      worst = std::max(worst, o.colwise().norm().maxCoeff());
    }
  }
  return worst;
}

}  // namespace t2s
