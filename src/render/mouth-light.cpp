#include "think2sing/render/mouth-light.h"

#include <algorithm>
#include <cmath>

namespace t2s {
namespace {

float distance(const std::vector<float>& lm, int a, int b) {
  float s = 0.0f;
  for (int k = 0; k < 3; ++k) s += std::pow(lm[static_cast<std::size_t>(a * 3 + k)] - lm[static_cast<std::size_t>(b * 3 + k)], 2.0f);
  return std::sqrt(s);
}

}  // namespace

float mouth_opening_area(const HeadModel& head, const float* vertices) {
  std::vector<float> lm(kNumLandmarks * 3);
  head.landmarks68(vertices, lm.data());
  // inner lips: 60 and 64 the corners, 61-63 the upper lip over 67-65 the lower
  const float height = (distance(lm, 61, 67) + distance(lm, 62, 66) + distance(lm, 63, 65)) / 3.0f;
  return height * distance(lm, 60, 64) * 0.785398f;
}

float mouth_light(float area_m2) {
  // 0.5 cm^2: the ICT scan's lips at rest part by a hair (0.4 cm^2); 10 cm^2: a jaw open wide (the
  // gallery's /a/ 9.2, its /u/ 2.6)
  const float t = std::clamp((area_m2 - 0.5e-4f) / (10.0e-4f - 0.5e-4f), 0.0f, 1.0f);
  return kMouthShadeFloor + (1.0f - kMouthShadeFloor) * t * t * (3.0f - 2.0f * t);
}

void shade_mouth_inside(const HeadModel& head, const float* vertices, const float* colors, std::vector<float>& out) {
  out.assign(colors, colors + head.num_vertices() * 3);
  const auto& inside = head.mouth_inside();
  if (inside.empty()) return;
  const float light = mouth_light(mouth_opening_area(head, vertices));
  for (int i : inside) {
    for (std::size_t k = 0; k < 3; ++k) out[static_cast<std::size_t>(i) * 3 + k] *= light;
  }
}

}  // namespace t2s
