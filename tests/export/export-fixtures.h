#pragma once
// Inputs of the export tests: a sung-looking motion for the built-in head, and a FLAME-like head
// (no names, no colours) whose joints move with the expression and which has pose correctives,
// as FLAME's do: built from t2s-head-v1's arrays, since FLAME itself cannot be shipped.
#include <cmath>
#include <map>
#include <string>

#include "think2sing/head/builtin-head.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/io/npz.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::test {

// Index of an expression name in a head, or -1.
inline int expression_index(const HeadModel& head, const std::string& name) {
  const auto& n = head.expression_names();
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (n[k] == name) return static_cast<int>(k);
  }
  return -1;
}

// `seconds` of singing-like motion at `fps`: jaw opening 0..0.3 rad at 0.75 Hz (peak at
// t = 1/3 s + k * 4/3 s), a smile 0..0.8 at 0.5 Hz, brows, a 0.15 rad nod at 0.4 Hz, a slow
// 0.1 rad sway of the whole head. Expression names are the built-in head's.
inline MotionSequence singing_motion(double seconds, float fps) {
  const auto head = make_builtin_head();
  const std::size_t frames = static_cast<std::size_t>(std::lround(seconds * fps));
  MotionSequence m = MotionSequence::zeros(frames, head->num_expressions(), fps, head->id());
  m.expression_names = head->expression_names();
  const std::size_t e = m.num_expressions;
  const int smile_l = expression_index(*head, "mouthSmileLeft"), smile_r = expression_index(*head, "mouthSmileRight");
  const int brows = expression_index(*head, "browInnerUp");
  constexpr double kTau = 6.283185307179586;
  for (std::size_t t = 0; t < frames; ++t) {
    const double s = static_cast<double>(t) / fps;
    const double smile = 0.4 * (1.0 - std::cos(kTau * 0.5 * s));
    m.expression[t * e + static_cast<std::size_t>(smile_l)] = static_cast<float>(smile);
    m.expression[t * e + static_cast<std::size_t>(smile_r)] = static_cast<float>(0.9 * smile);
    m.expression[t * e + static_cast<std::size_t>(brows)] = static_cast<float>(0.3 + 0.3 * std::sin(kTau * 0.3 * s));
    m.jaw_pose[t * 3] = static_cast<float>(0.15 * (1.0 + std::sin(kTau * 0.75 * s)));
    m.neck_pose[t * 3] = static_cast<float>(0.15 * std::sin(kTau * 0.4 * s));
    m.neck_pose[t * 3 + 1] = static_cast<float>(0.1 * std::sin(kTau * 0.23 * s));
    m.global_pose[t * 3 + 2] = static_cast<float>(0.1 * std::sin(kTau * 0.1 * s));
  }
  return m;
}

// t2s-head-v1's arrays as an unnamed, colourless FLAME-like model: the jaw and neck joints
// regress 20 % from a vertex that the expressions move (so J depends on psi), and, when
// `pose_correctives`, smooth pose-corrective directions of a few millimetres per radian.
inline LinearHeadModelData flame_like_data(bool pose_correctives) {
  LinearHeadModelData d = build_builtin_head_data();
  d.id = "flame:synthetic";
  d.expression_names.clear();
  d.vertex_colors.clear();
  const std::size_t v = d.num_vertices, e = d.num_expression;
  // The two vertices that the expressions move most.
  std::size_t first = 0, second = 0;
  double best1 = 0.0, best2 = 0.0;
  for (std::size_t i = 0; i < v; ++i) {
    double m = 0.0;
    for (std::size_t c = 0; c < 3 * e; ++c) m = std::max(m, double(std::abs(d.exprdirs[i * 3 * e + c])));
    if (m > best1) {
      second = first, best2 = best1;
      first = i, best1 = m;
    } else if (m > best2) {
      second = i, best2 = m;
    }
  }
  for (std::size_t j : {std::size_t{1}, std::size_t{2}}) {
    float* row = d.j_regressor.data() + j * v;
    for (std::size_t i = 0; i < v; ++i) row[i] *= 0.8f;
    row[j == 1 ? second : first] += 0.2f;
  }
  if (pose_correctives) {
    d.posedirs.assign(v * 3 * kNumPoseFeatures, 0.0f);
    for (std::size_t i = 0; i < v; ++i) {
      const float y = d.v_template[i * 3 + 1], z = d.v_template[i * 3 + 2];
      for (int c = 0; c < 3; ++c) {
        for (std::size_t f = 0; f < 18; ++f) {  // neck and jaw features
          d.posedirs[(i * 3 + c) * kNumPoseFeatures + f] =
              0.004f * std::sin(20.0f * y + 7.0f * z + static_cast<float>(3 * f + c));
        }
      }
    }
  }
  return d;
}

// Writes `d` as a FLAME .npz in docs/HEAD.md's layout (separate exprdirs), for --head flame:PATH.
inline void write_flame_npz(const std::filesystem::path& path, const LinearHeadModelData& d) {
  const std::size_t v = d.num_vertices;
  std::map<std::string, NpyArray> a;
  a["v_template"] = npy_float32({v, 3}, d.v_template);
  a["shapedirs"] = npy_float32({v, 3, 1}, std::vector<float>(v * 3, 0.0f));
  a["exprdirs"] = npy_float32({v, 3, d.num_expression}, d.exprdirs);
  a["posedirs"] = npy_float32({v, 3, kNumPoseFeatures},
                              d.posedirs.empty() ? std::vector<float>(v * 3 * kNumPoseFeatures, 0.0f) : d.posedirs);
  a["J_regressor"] = npy_float32({kNumJoints, v}, d.j_regressor);
  a["weights"] = npy_float32({v, kNumJoints}, d.weights);
  a["kintree_table"] = npy_float32({2, kNumJoints}, {-1, 0, 1, 1, 1, 0, 1, 2, 3, 4});
  std::vector<float> f;
  for (const auto& tri : d.faces) f.insert(f.end(), tri.begin(), tri.end());
  a["f"] = npy_float32({d.faces.size(), 3}, f);
  std::vector<float> lf, lb;
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    lf.push_back(static_cast<float>(d.landmarks.face[l]));
    lb.insert(lb.end(), d.landmarks.barycentric[l].begin(), d.landmarks.barycentric[l].end());
  }
  a["lmk_faces_idx"] = npy_float32({kNumLandmarks}, lf);
  a["lmk_b_coords"] = npy_float32({kNumLandmarks, 3}, lb);
  write_npz(path, a);
}

}  // namespace t2s::test
