#pragma once
// The per-frame signals the annotator measures on a head, computed geometrically from landmarks
// relative to the neutral face (we have no video, so Action Units are measured on the mesh).
//
// With dL = landmark - neutral landmark (metres, global and neck pose zeroed; y up, x to the
// singer's left, z forward), and the lip mid-height m = (y51 + y57) / 2:
//   AU1  inner brow raiser   = max(0, mean dy of inner brow points 20, 21, 22, 23)
//   AU4  brow lowerer        = max(0, -mean dy of brow points 17..26) + max(0, -d(|x22 - x21|)) / 2
//   AU12 lip corner puller   = max(0, mean d(y_corner - m)) + max(0, d(|x54 - x48|)) / 4
//   AU15 lip corner depressor= max(0, -mean d(y_corner - m))
// Each AU is normalised per clip: AU / max(reference, clip maximum of AU), so a clip's strongest
// motion is at most 1 and small motions are not blown up. The reference is the AU the head shows at
// the matching ARKit shape of weight 1 (browInnerUp; browDown L+R; mouthSmile L+R; mouthFrown L+R)
// for heads with ARKit names, else 8, 6, 6 and 5 mm.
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

// Signals for a landmark sequence [T*68*3] of `head` (global/neck zeroed).
FaceSignals measure_face_signals(const HeadModel& head, const std::vector<float>& landmarks, std::size_t frames);

}  // namespace t2s
