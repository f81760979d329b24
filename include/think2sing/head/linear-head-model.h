#pragma once
// LinearHeadModel: a FLAME-style linear head model with linear blend skinning.
//
//   v_shaped = T + S·beta + E·psi                         (FLAME's betas = [shape, expression])
//   J        = J_regressor · v_shaped                     [5, 3]
//   v_posed  = v_shaped + P · vec(R_j - I), j = 1..4      (36 pose-corrective directions)
//   v        = sum_j w_j · A_j(theta, J) · v_posed        (A_j: world transform of joint j
//                                                          relative to its rest position)
// exactly as FLAME's lbs() (smplx lbs.py): relative rotations chained along the kinematic tree
// root -> neck -> {jaw, eye_left, eye_right}. Both the built-in t2s-head-v1 and FLAME .npz files
// are instances of it.
//
// Thread-safety: immutable after construction; every method is const and thread-safe.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/rotation.h"

namespace t2s {

inline constexpr std::size_t kNumPoseFeatures = 36;  // 4 non-root joints x 9 entries of (R - I)

// The arrays of a linear head model, in FLAME's layout (row-major, metres).
struct LinearHeadModelData {
  std::string id;
  std::size_t num_vertices = 0;                 // V
  std::size_t num_shape = 0;                    // S
  std::size_t num_expression = 0;               // E
  std::vector<float> v_template;                // [V, 3]
  std::vector<float> shapedirs;                 // [V, 3, S]
  std::vector<float> exprdirs;                  // [V, 3, E]
  std::vector<float> posedirs;                  // [V, 3, 36] or empty (no pose correctives)
  std::vector<float> j_regressor;               // [5, V]
  std::vector<float> weights;                   // [V, 5], rows sum to 1
  std::array<int, kNumJoints> parents{-1, 0, 1, 1, 1};
  std::vector<std::array<int, 3>> faces;        // [F, 3], counter-clockwise seen from outside
  std::array<std::vector<int>, kAllHeadRegions.size()> regions;  // indexed by HeadRegion
  LandmarkEmbedding landmarks;
  std::vector<std::string> expression_names;    // E names, or empty
  std::vector<float> vertex_colors;             // [V, 3] linear RGB albedo in [0, 1], or empty
  std::vector<std::array<int, 3>> preview_faces;  // [F', 3] over the same vertices, or empty (= faces)
  std::vector<int> mouth_inside;                // vertices inside the mouth, or empty
};

class LinearHeadModel final : public HeadModel {
 public:
  // Checks every array size and index; throws InternalError naming the array when inconsistent
  // (loaders check user files themselves and report InputError first).
  explicit LinearHeadModel(LinearHeadModelData data);

  const std::string& id() const override { return data_.id; }
  std::size_t num_vertices() const override { return data_.num_vertices; }
  std::size_t num_expressions() const override { return data_.num_expression; }
  std::size_t num_shape() const override { return data_.num_shape; }
  const std::vector<std::string>& expression_names() const override { return data_.expression_names; }
  const std::vector<std::array<int, 3>>& faces() const override { return data_.faces; }
  const std::vector<std::array<int, 3>>& preview_faces() const override {
    return data_.preview_faces.empty() ? data_.faces : data_.preview_faces;
  }
  const std::vector<int>& mouth_inside() const override { return data_.mouth_inside; }
  const std::vector<float>& template_vertices() const override { return data_.v_template; }
  const std::vector<int>& region(HeadRegion r) const override { return data_.regions[static_cast<std::size_t>(r)]; }
  const LandmarkEmbedding& landmark_embedding() const override { return data_.landmarks; }

  void vertices(const HeadPose& pose, const float* expression, std::size_t num_expression, const float* shape,
                std::size_t num_shape, float* out) const override;

  // Rest joint positions [5 * 3] for the given shape and expression (FLAME: J_regressor · v_shaped).
  std::array<float, kNumJoints * 3> joints(const float* expression, std::size_t num_expression, const float* shape,
                                           std::size_t num_shape) const;

  const LinearHeadModelData& data() const { return data_; }
  // Per-vertex albedo [V * 3]; empty when the model has none (FLAME).
  const std::vector<float>& vertex_colors() const { return data_.vertex_colors; }

 protected:
  void evaluate_frames(const MotionSequence& motion, SequenceOptions options, std::size_t begin, std::size_t end,
                       float* out) const override;

 private:
  // One frame given the expression offsets of the active vertices ([3 * |active|]).
  void pose_frame(const HeadPose& pose, const float* psi, const float* beta, const float* expression_offsets,
                  float* out) const;

  LinearHeadModelData data_;
  // Vertices that some expression direction moves, and E restricted to them: [3 * |active|, E].
  std::vector<int> active_;
  std::vector<float> active_exprdirs_;
  // J_regressor applied to the template and to the blend directions: [15], [15, S], [15, E].
  std::array<float, kNumJoints * 3> joints_template_{};
  std::vector<float> joint_shapedirs_;
  std::vector<float> joint_exprdirs_;
  // Skinning weights in compressed rows: vertex v uses joints skin_joint_[skin_begin_[v] ..
  // skin_begin_[v + 1]).
  std::vector<int> skin_begin_;
  std::vector<int> skin_joint_;
  std::vector<float> skin_weight_;
};


}  // namespace t2s
