#include "think2sing/motion/arkit-range.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"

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
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (std::size_t c = 0; c < kLiveLinkBlendShapes; ++c) {
      std::string n(livelink_columns()[c]);
      n[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(n[0])));
      out.push_back(n);
    }
    return out;
  }();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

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
