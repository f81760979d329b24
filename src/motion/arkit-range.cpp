#include "think2sing/motion/arkit-range.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

// (channel, where its negative part goes)
constexpr std::array<std::pair<const char*, const char*>, 14> kOpposites = {{
    {"eyeBlinkLeft", "eyeWideLeft"},       {"eyeWideLeft", "eyeBlinkLeft"},
    {"eyeBlinkRight", "eyeWideRight"},     {"eyeWideRight", "eyeBlinkRight"},
    {"mouthSmileLeft", "mouthFrownLeft"},  {"mouthFrownLeft", "mouthSmileLeft"},
    {"mouthSmileRight", "mouthFrownRight"}, {"mouthFrownRight", "mouthSmileRight"},
    {"browDownLeft", "browOuterUpLeft"},   {"browOuterUpLeft", "browDownLeft"},
    {"browDownRight", "browOuterUpRight"}, {"browOuterUpRight", "browDownRight"},
    {"browInnerUp", "browDownLeft"},       {"browInnerUp", "browDownRight"},
}};

bool is_arkit_name(const std::string& name) {
  const auto& names = arkit_channel_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

const std::array<std::string_view, kArkitChannels>& arkit_channel_names() {
  static const std::array<std::string_view, kArkitChannels> kNames = {
      "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeSquintLeft",
      "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
      "eyeSquintRight", "eyeWideRight", "jawForward", "jawRight", "jawLeft", "jawOpen", "mouthClose", "mouthFunnel",
      "mouthPucker", "mouthRight", "mouthLeft", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft",
      "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
      "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthPressLeft", "mouthPressRight",
      "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft", "mouthUpperUpRight", "browDownLeft",
      "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight", "cheekPuff", "cheekSquintLeft",
      "cheekSquintRight", "noseSneerLeft", "noseSneerRight", "tongueOut"};
  return kNames;
}

void fold_to_arkit_range(float* x, std::size_t frames, std::size_t E, const std::vector<std::string>& names) {
  if (names.size() < E) throw InternalError("fold_to_arkit_range: fewer names than expression coefficients");
  auto index = [&](const char* n) -> int {
    for (std::size_t k = 0; k < E; ++k)
      if (names[k] == n) return static_cast<int>(k);
    return -1;
  };
  std::vector<std::pair<int, int>> moves;
  for (const auto& [from, to] : kOpposites) {
    const int a = index(from), b = index(to);
    if (a >= 0 && b >= 0) moves.emplace_back(a, b);
  }
  std::vector<bool> arkit(E);
  bool any = false;
  for (std::size_t k = 0; k < E; ++k) any |= (arkit[k] = is_arkit_name(names[k]));
  if (!any) return;
  std::vector<float> row(E);
  for (std::size_t t = 0; t < frames; ++t) {
    float* w = x + t * E;
    std::copy(w, w + E, row.begin());
    for (const auto& [a, b] : moves)
      if (row[static_cast<std::size_t>(a)] < 0.0f) w[b] -= row[static_cast<std::size_t>(a)];
    for (std::size_t k = 0; k < E; ++k)
      if (arkit[k]) w[k] = std::clamp(w[k], 0.0f, 1.0f);
  }
}

void fold_to_arkit_range(MotionSequence& m) {
  if (m.expression_names.empty() || m.num_expressions == 0) return;
  fold_to_arkit_range(m.expression.data(), m.frames(), m.num_expressions, m.expression_names);
}

}  // namespace t2s
