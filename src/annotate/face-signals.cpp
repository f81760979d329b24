#include "think2sing/annotate/face-signals.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

inline const float* pt(const float* lm, int i) { return lm + 3 * i; }
inline float dist(const float* a, const float* b) {
  float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The ARKit shapes whose full weight defines an AU's reference scale.
const std::array<std::vector<std::string>, 4>& reference_shapes() {
  static const std::array<std::vector<std::string>, 4> s = {{
      {"browInnerUp"},
      {"browDownLeft", "browDownRight"},
      {"mouthSmileLeft", "mouthSmileRight"},
      {"mouthFrownLeft", "mouthFrownRight"},
  }};
  return s;
}
constexpr std::array<float, 4> kFallbackScale = {0.008f, 0.006f, 0.006f, 0.005f};

std::array<float, 4> reference_scales(const HeadModel& head) {
  std::array<float, 4> scale = kFallbackScale;
  const auto& names = head.expression_names();
  if (names.empty()) return scale;
  std::vector<float> neutral(kNumLandmarks * 3), lm(kNumLandmarks * 3), verts(head.num_vertices() * 3);
  head.landmarks68(head.template_vertices().data(), neutral.data());
  for (std::size_t a = 0; a < 4; ++a) {
    std::vector<float> expr(head.num_expressions(), 0.0f);
    bool found = false;
    for (const auto& shape : reference_shapes()[a]) {
      auto it = std::find(names.begin(), names.end(), shape);
      if (it != names.end()) {
        expr[static_cast<std::size_t>(it - names.begin())] = 1.0f;
        found = true;
      }
    }
    if (!found) continue;
    head.vertices(HeadPose{}, expr.data(), expr.size(), nullptr, 0, verts.data());
    head.landmarks68(verts.data(), lm.data());
    float raw = raw_action_units(lm.data(), neutral.data())[a];
    if (raw > 1e-4f) scale[a] = raw;  // a shape that does not move the AU keeps the fallback
  }
  return scale;
}

}  // namespace

std::array<float, 4> raw_action_units(const float* lm, const float* neutral) {
  auto dy = [&](int i) { return pt(lm, i)[1] - pt(neutral, i)[1]; };
  std::array<float, 4> au{};
  // AU1: inner brows up.
  au[0] = std::max(0.0f, (dy(20) + dy(21) + dy(22) + dy(23)) / 4.0f);
  // AU4: brows down and drawn together.
  float mean_dy = 0.0f;
  for (int i = landmarks::kBrowsBegin; i < landmarks::kBrowsEnd; ++i) mean_dy += dy(i);
  mean_dy /= 10.0f;
  float inner_now = std::abs(pt(lm, 22)[0] - pt(lm, 21)[0]);
  float inner_neutral = std::abs(pt(neutral, 22)[0] - pt(neutral, 21)[0]);
  au[1] = std::max(0.0f, -mean_dy) + std::max(0.0f, inner_neutral - inner_now) * 0.5f;
  // AU12/AU15: lip corners up/down relative to the lips' mid-height (cancels jaw opening).
  auto corner_rel = [&](const float* l) {
    float mid = 0.5f * (pt(l, 51)[1] + pt(l, 57)[1]);
    return 0.5f * ((pt(l, 48)[1] - mid) + (pt(l, 54)[1] - mid));
  };
  float d_corner = corner_rel(lm) - corner_rel(neutral);
  float widen = std::abs(pt(lm, 54)[0] - pt(lm, 48)[0]) - std::abs(pt(neutral, 54)[0] - pt(neutral, 48)[0]);
  au[2] = std::max(0.0f, d_corner) + std::max(0.0f, widen) * 0.25f;
  au[3] = std::max(0.0f, -d_corner);
  return au;
}

float eyelid_gap(const float* lm) {
  return 0.25f * (dist(pt(lm, 37), pt(lm, 41)) + dist(pt(lm, 38), pt(lm, 40)) + dist(pt(lm, 43), pt(lm, 47)) +
                  dist(pt(lm, 44), pt(lm, 46)));
}

float inner_lip_gap(const float* lm) { return dist(pt(lm, 62), pt(lm, 66)); }

FaceSignals measure_face_signals(const HeadModel& head, const std::vector<float>& lm, const std::vector<float>& jaw_reference,
                                 std::size_t frames) {
  if (lm.size() != frames * kNumLandmarks * 3 || jaw_reference.size() != lm.size())
    throw InternalError("measure_face_signals: landmark arrays are not [T, 68, 3]");
  FaceSignals s;
  s.frames = frames;
  std::vector<float> neutral(kNumLandmarks * 3);
  head.landmarks68(head.template_vertices().data(), neutral.data());
  s.neutral_eye_gap_mm = eyelid_gap(neutral.data()) * 1000.0f;
  const float neutral_lip = inner_lip_gap(neutral.data());
  for (auto& a : s.au) a.resize(frames);
  s.eye_gap_mm.resize(frames);
  s.lip_gap_mm.resize(frames);
  for (std::size_t t = 0; t < frames; ++t) {
    const float* frame = &lm[t * kNumLandmarks * 3];
    auto au = raw_action_units(frame, &jaw_reference[t * kNumLandmarks * 3]);
    for (std::size_t a = 0; a < 4; ++a) s.au[a][t] = au[a];
    s.eye_gap_mm[t] = eyelid_gap(frame) * 1000.0f;
    s.lip_gap_mm[t] = (inner_lip_gap(frame) - neutral_lip) * 1000.0f;
  }
  s.au_scale = reference_scales(head);
  for (std::size_t a = 0; a < 4; ++a) {
    for (auto& v : s.au[a]) v /= s.au_scale[a];
  }
  return s;
}

}  // namespace t2s
