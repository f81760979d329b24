#include "think2sing/head/arkit-weights.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "think2sing/core/error.h"
#include "think2sing/motion/arkit-range.h"

namespace t2s {
namespace {
constexpr std::size_t kJawOpenChannel = 17;
}  // namespace

std::string arkit_key(std::string_view name) {
  std::string key;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if ((c == '_' || c == '.' || c == '-' || c == ' ') && i + 2 == name.size()) {
      const char side = static_cast<char>(std::tolower(static_cast<unsigned char>(name[i + 1])));
      if (side == 'l') return key + "left";
      if (side == 'r') return key + "right";
    }
    if (std::isalnum(c)) key += static_cast<char>(std::tolower(c));
  }
  return key;
}

std::optional<std::size_t> arkit_channel(std::string_view name) {
  static const auto kKeys = [] {
    std::array<std::string, kArkitChannels> keys;
    for (std::size_t c = 0; c < kArkitChannels; ++c) keys[c] = arkit_key(arkit_channel_names()[c]);
    return keys;
  }();
  const std::string key = arkit_key(name);
  for (std::size_t c = 0; c < kArkitChannels; ++c) {
    if (kKeys[c] == key) return c;
  }
  return std::nullopt;
}

ArkitWeights arkit_weights(const MotionSequence& motion, const HeadModel& head) {
  const auto& names = head.expression_names();
  if (names.empty()) {
    throw UserError(fmt::format("head '{}' has an unnamed expression basis (FLAME): ARKit weights need a head with "
                                "ARKit-named blendshapes",
                                head.id()));
  }
  const std::size_t e = motion.num_expressions;
  if (e > names.size()) {
    throw UserError(fmt::format("the motion has {} expression coefficients but head '{}' has {}", e, head.id(),
                                names.size()));
  }
  std::array<int, kArkitChannels> source;
  source.fill(-1);
  for (std::size_t k = 0; k < e; ++k) {
    if (const auto c = arkit_channel(names[k])) source[*c] = static_cast<int>(k);
  }
  ArkitWeights out;
  out.frames = motion.frames();
  out.weights.assign(out.frames * kArkitChannels, 0.0f);
  for (std::size_t c = 0; c < kArkitChannels; ++c) out.driven[c] = source[c] >= 0;
  out.driven[kJawOpenChannel] = true;
  std::vector<float> folded = motion.expression;
  fold_to_arkit_range(folded.data(), out.frames, e, names);
  for (std::size_t t = 0; t < out.frames; ++t) {
    float* row = out.weights.data() + t * kArkitChannels;
    for (std::size_t c = 0; c < kArkitChannels; ++c) {
      if (source[c] >= 0) row[c] = folded[t * e + static_cast<std::size_t>(source[c])];
    }
    row[kJawOpenChannel] += motion.jaw_pose[t * 3] / kJawOpenRadians;
    for (std::size_t c = 0; c < kArkitChannels; ++c) row[c] = std::clamp(row[c], 0.0f, 1.0f);
  }
  return out;
}

MotionSequence drive_motion(const MotionSequence& motion, const HeadModel& made_for, const HeadModel& target) {
  if (&made_for == &target || made_for.id() == target.id()) return motion;
  const ArkitWeights w = arkit_weights(motion, made_for);
  const auto& names = target.expression_names();
  if (names.empty()) {
    throw UserError(fmt::format("head '{}' has no ARKit-named blendshapes: a motion made for '{}' cannot drive it",
                                target.id(), made_for.id()));
  }
  MotionSequence out = motion;
  out.head_model = target.id();
  out.num_expressions = names.size();
  out.expression_names = names;
  out.expression.assign(w.frames * names.size(), 0.0f);
  bool jaw_blendshape = false;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto c = arkit_channel(names[k]);
    if (!c) continue;
    jaw_blendshape = jaw_blendshape || *c == kJawOpenChannel;
    for (std::size_t t = 0; t < w.frames; ++t) out.expression[t * names.size() + k] = w.weight(t, *c);
  }
  if (jaw_blendshape) std::fill(out.jaw_pose.begin(), out.jaw_pose.end(), 0.0f);
  return out;
}

}  // namespace t2s
