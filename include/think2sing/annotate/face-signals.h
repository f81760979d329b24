#pragma once
// The per-frame signals the annotator measures on a head, computed geometrically from landmarks
// relative to the neutral face (we have no video, so Action Units are measured on the mesh).
//
// With dL = landmark - reference landmark (metres, global and neck pose zeroed; y up, x to the
// singer's left, z forward), and the lip mid-height m = (y51 + y57) / 2:
//   AU1  inner brow raiser   = max(0, mean dy of inner brow points 20, 21, 22, 23)
//   AU4  brow lowerer        = max(0, -mean dy of brow points 17..26) + max(0, -d(|x22 - x21|)) / 2
//   AU12 lip corner puller   = max(0, mean d(y_corner - m)) + max(0, d(|x54 - x48|)) / 4
//   AU15 lip corner depressor= max(0, -mean d(y_corner - m))
// The reference of frame t is the head with a neutral expression and frame t's jaw pose, so the
// jaw's own geometry does not count as an expression: opening the jaw lifts the lip corners against
// the lips' mid-height (on t2s-head-v1 a 0.2 rad opening alone reads as AU12 0.2 of a full smile and
// takes 0.2 off a frown), which made singing read as smiling and a smile's measured height depend on
// the syllable under it.
// Each AU is normalised by a fixed reference, the same for every clip: the AU the head shows at the
// matching ARKit shape of weight 1 (browInnerUp; browDown L+R; mouthSmile L+R; mouthFrown L+R) for
// heads with ARKit names, else 8, 6, 6 and 5 mm. 1 is a full-weight shape; values can pass it.
// Eyelid gap: mean of |37-41|, |38-40| (right eye) and |43-47|, |44-46| (left eye), mm.
// Lip gap: |62-66| (inner lips) minus its neutral value, mm.
#include <array>
#include <cstddef>
#include <vector>

#include "think2sing/head/head-model.h"

namespace t2s {

enum class ActionUnit { kAU1 = 0, kAU4 = 1, kAU12 = 2, kAU15 = 3 };

struct FaceSignals {
  std::size_t frames = 0;
  std::array<std::vector<float>, 4> au;        // normalised [T] per ActionUnit
  std::array<float, 4> au_scale{};             // the normaliser used (metres)
  std::vector<float> eye_gap_mm;               // [T]
  float neutral_eye_gap_mm = 0.0f;
  std::vector<float> lip_gap_mm;               // [T], relative to neutral
};

// Raw (metres) AU values of one landmark frame [68*3] against neutral [68*3].
std::array<float, 4> raw_action_units(const float* landmarks, const float* neutral);
float eyelid_gap(const float* landmarks);  // metres
float inner_lip_gap(const float* landmarks);  // metres

// Signals for a landmark sequence [T*68*3] of `head` (global/neck zeroed); `jaw_reference` [T*68*3]:
// the same frames' landmarks with a neutral expression and the frame's jaw pose.
FaceSignals measure_face_signals(const HeadModel& head, const std::vector<float>& landmarks,
                                 const std::vector<float>& jaw_reference, std::size_t frames);

}  // namespace t2s
