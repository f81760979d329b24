#pragma once
// The motion file (.npz), FLAME layout, readable by numpy:
//   expression  float32 [T, E]   expression coefficients (FLAME psi, or the built-in head's
//                                ARKit-named blendshape weights)
//   jaw_pose    float32 [T, 3]   axis-angle, radians
//   neck_pose   float32 [T, 3]   axis-angle, radians   (optional on read: zeros)
//   global_pose float32 [T, 3]   axis-angle, radians   (optional on read: zeros)
//   fps         float32 scalar   frames per second
//   head_model  unicode scalar   head model id, e.g. "t2s-head-v1" (optional on read: "unknown")
//   expression_names unicode [E] optional; always written for the built-in head
// Reading also accepts float64 (and integer) arrays and 1-element fps arrays.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace t2s {

struct MotionSequence {
  float fps = 30.0f;
  std::string head_model = "unknown";
  std::size_t num_expressions = 0;          // E
  std::vector<float> expression;            // [T * E], row-major
  std::vector<float> jaw_pose;              // [T * 3]
  std::vector<float> neck_pose;             // [T * 3]
  std::vector<float> global_pose;           // [T * 3]
  std::vector<std::string> expression_names;  // empty or E names

  std::size_t frames() const { return jaw_pose.size() / 3; }
  // The coefficient named `name` (ARKit spelling for the built-in head), or -1 (unnamed or absent).
  int expression_index(const std::string& name) const {
    for (std::size_t k = 0; k < expression_names.size(); ++k)
      if (expression_names[k] == name) return static_cast<int>(k);
    return -1;
  }
  double duration() const { return fps > 0 ? static_cast<double>(frames()) / fps : 0.0; }
  // An all-zero (neutral) sequence of T frames.
  static MotionSequence zeros(std::size_t frames, std::size_t num_expressions, float fps, std::string head_model);
};

// Checks shapes, fps > 0 and finite values; throws UserError "SOURCE: ..." naming the key and frame.
void validate_motion(const MotionSequence& motion, const std::string& source);

// Reads and validates a motion file. Throws InputError/UserError with the file name.
MotionSequence read_motion(const std::filesystem::path& path);

// Validates and writes atomically (stored members, like np.savez). Deterministic bytes.
void write_motion(const std::filesystem::path& path, const MotionSequence& motion);

}  // namespace t2s
