#include "think2sing/motion/jaw-voicing.h"

#include <algorithm>
#include <cmath>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/loudness.h"
#include "think2sing/core/error.h"

namespace t2s {

namespace {
// One-pole envelope follower over [first, last) in place: attack while rising, release while falling;
// it starts at the first value, so a song's edges are not faded in.
template <typename It>
void follow(It first, It last, double attack, double release) {
  double state = first != last ? *first : 0.0;
  for (It it = first; it != last; ++it) {
    const double k = *it > state ? attack : release;
    state = k * state + (1.0 - k) * *it;
    *it = static_cast<float>(state);
  }
}

void smooth(std::vector<float>& x, double fps, const JawVoicingConfig& config) {
  const double attack = std::exp(-1.0 / (config.attack_s * fps)), release = std::exp(-1.0 / (config.release_s * fps));
  follow(x.begin(), x.end(), attack, release);
  follow(x.rbegin(), x.rend(), attack, release);
  for (float& v : x) v = std::clamp(static_cast<float>(v * config.gain), 0.0f, 1.0f);
}
}  // namespace

JawVoicing jaw_voicing(const FrameFeatures& f, const JawVoicingConfig& config) {
  const std::size_t T = f.frames();
  JawVoicing out{std::vector<float>(T, 0.0f), std::vector<float>(T, 0.0f)};
  std::vector<double> levels;
  for (std::size_t k = 0; k < T; ++k)
    if (f.loudness_dbfs[k] > kSilenceDbfs + 30.0) levels.push_back(f.loudness_dbfs[k]);
  if (levels.empty()) return out;  // digital silence throughout: nobody sings
  const double gate = percentile(std::move(levels), 0.95) - config.below_peak_db;
  for (std::size_t k = 0; k < T; ++k) {
    if (f.loudness_dbfs[k] < gate) continue;
    out.loud[k] = 1.0f;
    if (f.f0_hz[k] > 0.0f) out.sung[k] = std::clamp(f.voicing[k], 0.0f, 1.0f);
  }
  const double fps = f.fps > 0 ? f.fps : kDefaultMotionFps;
  smooth(out.loud, fps, config);
  smooth(out.sung, fps, config);
  return out;
}

void apply_jaw_voicing(MotionSequence& motion, const JawVoicing& voicing, double mean_opening,
                       const JawVoicingConfig& config) {
  if (voicing.loud.size() != motion.frames() || voicing.sung.size() != motion.frames())
    throw UserError("jaw voicing: " + std::to_string(voicing.loud.size()) + " envelope values for " +
                    std::to_string(motion.frames()) + " motion frames");
  const double floor = config.open_fraction * std::max(0.0, mean_opening);
  for (std::size_t k = 0; k < motion.frames(); ++k) {
    float* jaw = motion.jaw_pose.data() + 3 * k;
    const float open = voicing.loud[k];
    jaw[0] = open * std::max(jaw[0], static_cast<float>(voicing.sung[k] * floor));
    jaw[1] *= open;
    jaw[2] *= open;
  }
}

}  // namespace t2s
