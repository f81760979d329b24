#pragma once
// The light that reaches the inside of the mouth through the lips' opening: a stand-in for the
// occlusion a rasterizer without shadows cannot give. Through a wide /a/ the teeth and tongue are
// lit; through the small opening of an /u/ or parted lips they sit in the mouth's shade, as they
// do on a face (without it a funnelled /u/ showed two bright white incisors filling the opening).
// The opening is measured on the frame's inner-lip landmarks (60-67); the head names the vertices
// inside its mouth (HeadModel::mouth_inside(), the ICT head's teeth, gums, tongue and socket).
#include <vector>

#include "think2sing/head/head-model.h"

namespace t2s {

// The opening's area (inner-lip height x corner-to-corner width x pi / 4, square metres) of a
// vertex array [V * 3] of `head`.
float mouth_opening_area(const HeadModel& head, const float* vertices);

// The share of light inside the mouth for an opening of `area_m2`: kMouthShadeFloor when the
// lips are all but closed, rising smoothly to 1 at a wide-open /a/ (10 cm^2).
inline constexpr float kMouthShadeFloor = 0.12f;
float mouth_light(float area_m2);

// `colors` [V * 3] into `out` with the head's mouth_inside() vertices scaled by the frame's mouth
// light (`out` = `colors` for a head that names none).
void shade_mouth_inside(const HeadModel& head, const float* vertices, const float* colors, std::vector<float>& out);

}  // namespace t2s
