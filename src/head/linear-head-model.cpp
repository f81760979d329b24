#include "think2sing/head/linear-head-model.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Mat3 = Eigen::Matrix3f;
using Vec3 = Eigen::Vector3f;

// Frames whose expression blend is evaluated as one matrix product.
constexpr std::size_t kBatchFrames = 32;

void require(bool ok, const std::string& id, const std::string& what) {
  if (!ok) throw InternalError("head model '" + id + "': " + what);
}

Mat3 to_matrix(const std::array<float, 9>& r) {
  Mat3 m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return m;
}

}  // namespace


LinearHeadModel::LinearHeadModel(LinearHeadModelData data) : data_(std::move(data)) {
  const auto& d = data_;
  const std::size_t v = d.num_vertices, s = d.num_shape, e = d.num_expression;
  const std::string& id = d.id;
  require(v > 0, id, "no vertices");
  require(d.v_template.size() == v * 3, id, "v_template must be [V, 3]");
  require(d.shapedirs.size() == v * 3 * s, id, "shapedirs must be [V, 3, S]");
  require(d.exprdirs.size() == v * 3 * e, id, "exprdirs must be [V, 3, E]");
  require(d.posedirs.empty() || d.posedirs.size() == v * 3 * kNumPoseFeatures, id, "posedirs must be [V, 3, 36]");
  require(d.j_regressor.size() == kNumJoints * v, id, "J_regressor must be [5, V]");
  require(d.weights.size() == v * kNumJoints, id, "weights must be [V, 5]");
  require(d.expression_names.empty() || d.expression_names.size() == e, id, "expression_names must have E names");
  require(d.vertex_colors.empty() || d.vertex_colors.size() == v * 3, id, "vertex_colors must be [V, 3]");
  require(d.parents[0] < 0, id, "joint 0 must be the root");
  for (std::size_t j = 1; j < kNumJoints; ++j) {
    require(d.parents[j] >= 0 && static_cast<std::size_t>(d.parents[j]) < j, id, "kintree parents must precede children");
  }
  for (const auto& f : d.faces) {
    for (int i : f) require(i >= 0 && static_cast<std::size_t>(i) < v, id, "face index out of range");
  }
  for (const auto& f : d.preview_faces) {
    for (int i : f) require(i >= 0 && static_cast<std::size_t>(i) < v, id, "preview face index out of range");
  }
  for (int i : d.mouth_inside) require(i >= 0 && static_cast<std::size_t>(i) < v, id, "mouth_inside vertex out of range");
  for (const auto& r : d.regions) {
    for (int i : r) require(i >= 0 && static_cast<std::size_t>(i) < v, id, "region vertex out of range");
  }
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    const int f = d.landmarks.face[l];
    require(f >= 0 && static_cast<std::size_t>(f) < d.faces.size(), id, "landmark face out of range");
  }

  // Active vertices: those that some expression direction moves.
  for (std::size_t i = 0; i < v; ++i) {
    const float* row = d.exprdirs.data() + i * 3 * e;
    if (std::any_of(row, row + 3 * e, [](float x) { return x != 0.0f; })) active_.push_back(static_cast<int>(i));
  }
  active_exprdirs_.resize(active_.size() * 3 * e);
  for (std::size_t a = 0; a < active_.size(); ++a) {
    std::copy_n(d.exprdirs.data() + static_cast<std::size_t>(active_[a]) * 3 * e, 3 * e, active_exprdirs_.data() + a * 3 * e);
  }

  // J = J_regressor · (T + S beta + E psi) is linear: precompute the three parts.
  Eigen::Map<const RowMatrix> jr(d.j_regressor.data(), kNumJoints, v);
  Eigen::Map<const RowMatrix> tmpl(d.v_template.data(), v, 3);
  Eigen::Map<RowMatrix>(joints_template_.data(), kNumJoints, 3) = jr * tmpl;
  auto regress_dirs = [&](const std::vector<float>& dirs, std::size_t k) {
    std::vector<float> out(kNumJoints * 3 * k, 0.0f);
    if (k == 0) return out;
    Eigen::Map<const RowMatrix> m(dirs.data(), v, 3 * k);
    Eigen::Map<RowMatrix>(out.data(), kNumJoints, 3 * k) = jr * m;
    return out;
  };
  joint_shapedirs_ = regress_dirs(d.shapedirs, s);
  joint_exprdirs_ = regress_dirs(d.exprdirs, e);

  skin_begin_.reserve(v + 1);
  skin_begin_.push_back(0);
  for (std::size_t i = 0; i < v; ++i) {
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      const float w = d.weights[i * kNumJoints + j];
      if (w != 0.0f) {
        skin_joint_.push_back(static_cast<int>(j));
        skin_weight_.push_back(w);
      }
    }
    skin_begin_.push_back(static_cast<int>(skin_joint_.size()));
  }
}

std::array<float, kNumJoints * 3> LinearHeadModel::joints(const float* expression, std::size_t num_expression,
                                                          const float* shape, std::size_t num_shape) const {
  std::array<float, kNumJoints * 3> j = joints_template_;
  const std::size_t s = data_.num_shape, e = data_.num_expression;
  for (std::size_t r = 0; r < kNumJoints * 3; ++r) {
    float acc = 0.0f;
    for (std::size_t k = 0; k < std::min(num_shape, s); ++k) acc += joint_shapedirs_[r * s + k] * shape[k];
    for (std::size_t k = 0; k < std::min(num_expression, e); ++k) acc += joint_exprdirs_[r * e + k] * expression[k];
    j[r] += acc;
  }
  return j;
}

void LinearHeadModel::vertices(const HeadPose& pose, const float* expression, std::size_t num_expression,
                               const float* shape, std::size_t num_shape, float* out) const {
  const std::size_t e = data_.num_expression, s = data_.num_shape;
  if (num_expression > e || num_shape > s) {
    throw UserError("head model '" + data_.id + "' has " + std::to_string(e) + " expression and " + std::to_string(s) +
                    " shape coefficients, got " + std::to_string(num_expression) + " and " + std::to_string(num_shape));
  }
  std::vector<float> psi(e, 0.0f), beta(s, 0.0f);
  if (num_expression) std::copy_n(expression, num_expression, psi.begin());
  if (num_shape) std::copy_n(shape, num_shape, beta.begin());
  std::vector<float> offsets(active_.size() * 3, 0.0f);
  if (e > 0 && !active_.empty()) {
    Eigen::Map<const RowMatrix> dirs(active_exprdirs_.data(), active_.size() * 3, e);
    Eigen::Map<Eigen::VectorXf>(offsets.data(), offsets.size()) = dirs * Eigen::Map<const Eigen::VectorXf>(psi.data(), e);
  }
  pose_frame(pose, psi.data(), beta.data(), offsets.data(), out);
}

void LinearHeadModel::evaluate_frames(const MotionSequence& motion, SequenceOptions options, std::size_t begin,
                                      std::size_t end, float* out) const {
  const std::size_t e = data_.num_expression, me = motion.num_expressions, v = data_.num_vertices;
  const std::size_t na = active_.size() * 3;
  std::vector<float> beta(data_.num_shape, 0.0f);
  RowMatrix psi = RowMatrix::Zero(kBatchFrames, std::max<std::size_t>(e, 1));
  RowMatrix offsets(kBatchFrames, std::max<std::size_t>(na, 1));
  for (std::size_t b0 = begin; b0 < end; b0 += kBatchFrames) {
    const std::size_t n = std::min(kBatchFrames, end - b0);
    psi.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < me; ++k) psi(i, k) = motion.expression[(b0 + i) * me + k];
    }
    if (e > 0 && na > 0) {
      // [n, E] x [E, 3A] -> [n, 3A]: one matrix product per block instead of n matrix-vector products.
      Eigen::Map<const RowMatrix> dirs(active_exprdirs_.data(), na, e);
      offsets.topRows(n).noalias() = psi.topRows(n) * dirs.transpose();
    } else {
      offsets.setZero();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const HeadPose pose = frame_pose(motion, b0 + i, options);
      pose_frame(pose, psi.row(i).data(), beta.data(), offsets.row(i).data(), out + (b0 + i - begin) * v * 3);
    }
  }
}

void LinearHeadModel::pose_frame(const HeadPose& pose, const float* psi, const float* beta,
                                 const float* expression_offsets, float* out) const {
  const auto& d = data_;
  const std::size_t v = d.num_vertices, s = d.num_shape;

  // v_shaped = T + S beta + E psi.
  std::copy(d.v_template.begin(), d.v_template.end(), out);
  Eigen::Map<Eigen::VectorXf> verts(out, v * 3);
  if (s > 0 && std::any_of(beta, beta + s, [](float x) { return x != 0.0f; })) {
    verts += Eigen::Map<const RowMatrix>(d.shapedirs.data(), v * 3, s) * Eigen::Map<const Eigen::VectorXf>(beta, s);
  }
  for (std::size_t a = 0; a < active_.size(); ++a) {
    float* p = out + static_cast<std::size_t>(active_[a]) * 3;
    p[0] += expression_offsets[a * 3];
    p[1] += expression_offsets[a * 3 + 1];
    p[2] += expression_offsets[a * 3 + 2];
  }
  const auto joints_flat = joints(psi, d.num_expression, beta, s);

  // Rotations of the five joints (global, neck, jaw, left eye, right eye).
  std::array<Mat3, kNumJoints> rot;
  rot[0] = to_matrix(rodrigues(pose.global));
  rot[1] = to_matrix(rodrigues(pose.neck));
  rot[2] = to_matrix(rodrigues(pose.jaw));
  rot[3] = to_matrix(rodrigues({pose.eyes[0], pose.eyes[1], pose.eyes[2]}));
  rot[4] = to_matrix(rodrigues({pose.eyes[3], pose.eyes[4], pose.eyes[5]}));

  // Pose correctives: P · vec(R_j - I) for j = 1..4 (smplx: pose_feature @ posedirs).
  if (!d.posedirs.empty()) {
    Eigen::Matrix<float, kNumPoseFeatures, 1> feature;
    for (std::size_t j = 1; j < kNumJoints; ++j) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) feature((j - 1) * 9 + r * 3 + c) = rot[j](r, c) - (r == c ? 1.0f : 0.0f);
      }
    }
    if (!feature.isZero(0.0f)) {
      verts += Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, kNumPoseFeatures, Eigen::RowMajor>>(
                   d.posedirs.data(), v * 3, kNumPoseFeatures) * feature;
    }
  }

  // Forward kinematics: G_j = G_parent · [R_j | J_j - J_parent]; A_j = G_j · [I | -J_j].
  std::array<Vec3, kNumJoints> joint;
  for (std::size_t j = 0; j < kNumJoints; ++j) joint[j] = Vec3(joints_flat[j * 3], joints_flat[j * 3 + 1], joints_flat[j * 3 + 2]);
  std::array<Mat3, kNumJoints> g_rot;
  std::array<Vec3, kNumJoints> g_t;
  std::array<Eigen::Matrix<float, 3, 4>, kNumJoints> a;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int p = d.parents[j];
    if (p < 0) {
      g_rot[j] = rot[j];
      g_t[j] = joint[j];
    } else {
      g_rot[j] = g_rot[p] * rot[j];
      g_t[j] = g_rot[p] * (joint[j] - joint[p]) + g_t[p];
    }
    a[j].leftCols<3>() = g_rot[j];
    a[j].col(3) = g_t[j] - g_rot[j] * joint[j];
  }

  // Linear blend skinning.
  for (std::size_t i = 0; i < v; ++i) {
    float* p = out + i * 3;
    const Eigen::Vector4f x(p[0], p[1], p[2], 1.0f);
    const int b = skin_begin_[i], en = skin_begin_[i + 1];
    Vec3 y;
    if (en - b == 1) {
      y = skin_weight_[b] * (a[skin_joint_[b]] * x);
    } else {
      Eigen::Matrix<float, 3, 4> m = Eigen::Matrix<float, 3, 4>::Zero();
      for (int k = b; k < en; ++k) m += skin_weight_[k] * a[skin_joint_[k]];
      y = m * x;
    }
    p[0] = y[0];
    p[1] = y[1];
    p[2] = y[2];
  }
}

}  // namespace t2s
