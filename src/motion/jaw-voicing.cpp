#include "think2sing/motion/jaw-voicing.h"

#include <algorithm>
#include <cmath>
#include <string>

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

// The follower forwards and backwards (time constants in seconds), then x * gain clamped to [0, 1].
void smooth(std::vector<float>& x, double fps, double attack_s, double release_s, double gain) {
  const double attack = std::exp(-1.0 / (attack_s * fps)), release = std::exp(-1.0 / (release_s * fps));
  follow(x.begin(), x.end(), attack, release);
  follow(x.rbegin(), x.rend(), attack, release);
  for (float& v : x) v = std::clamp(static_cast<float>(v * gain), 0.0f, 1.0f);
}

struct Envelopes {
  std::vector<float> loud, sung;
};

// loud: within below_peak_db of the song's 95th-percentile loudness; sung: loud and pitched, by
// pitch confidence; unsmoothed. Empty when the song is digital silence throughout.
Envelopes raw_envelopes(const FrameFeatures& f, const JawVoicingConfig& config) {
  const std::size_t T = f.frames();
  std::vector<double> levels;
  for (std::size_t k = 0; k < T; ++k)
    if (f.loudness_dbfs[k] > kSilenceDbfs + 30.0) levels.push_back(f.loudness_dbfs[k]);
  if (levels.empty()) return {};
  Envelopes e{std::vector<float>(T, 0.0f), std::vector<float>(T, 0.0f)};
  const double gate = percentile(std::move(levels), 0.95) - config.below_peak_db;
  for (std::size_t k = 0; k < T; ++k) {
    if (f.loudness_dbfs[k] < gate) continue;
    e.loud[k] = 1.0f;
    if (f.f0_hz[k] > 0.0f) e.sung[k] = std::clamp(f.voicing[k], 0.0f, 1.0f);
  }
  return e;
}

// The raw envelopes smoothed with release_s.
Envelopes smoothed(Envelopes e, double fps, double release_s, const JawVoicingConfig& config) {
  if (fps <= 0) fps = kDefaultMotionFps;
  smooth(e.loud, fps, config.attack_s, release_s, config.gain);
  smooth(e.sung, fps, config.attack_s, release_s, config.gain);
  return e;
}

// [T] in [1 - syllable_depth, 1]: 1 at the voice's local loudness maximum, falling with the
// loudness under it (the consonants and breaths between syllables), smoothed.
std::vector<float> syllable_dynamics(const FrameFeatures& voice, const JawVoicingConfig& config) {
  const std::size_t T = voice.frames();
  const auto half = static_cast<std::ptrdiff_t>(config.syllable_window_s * voice.fps);
  std::vector<float> m(T);
  for (std::size_t k = 0; k < T; ++k) {
    float peak = voice.loudness_dbfs[k];
    for (std::ptrdiff_t j = -half; j <= half; ++j) {
      const auto i = std::clamp<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(k) + j, 0, static_cast<std::ptrdiff_t>(T) - 1);
      peak = std::max(peak, voice.loudness_dbfs[static_cast<std::size_t>(i)]);
    }
    const double under = std::clamp(1.0 + (voice.loudness_dbfs[k] - peak) / config.syllable_range_db, 0.0, 1.0);
    m[k] = static_cast<float>(1.0 - config.syllable_depth * (1.0 - under));
  }
  smooth(m, voice.fps, config.attack_s, config.syllable_release_s, 1.0);
  return m;
}
// [T] in [0, 1]: 1 inside the (padded) spans, or from the first one's start to the last one's end
// (config.voice_spans_edges_only), 0 elsewhere; smoothed like the envelopes.
std::vector<float> span_gate(const std::vector<Phrase>& spans, std::size_t frames, double fps,
                             const JawVoicingConfig& config) {
  if (fps <= 0) fps = kDefaultMotionFps;
  std::vector<float> g(frames, 0.0f);
  const auto open = [&](double start, double end) {
    const auto first = static_cast<std::ptrdiff_t>(std::ceil((start - config.voice_span_pad_s) * fps));
    const auto last = static_cast<std::ptrdiff_t>(std::floor((end + config.voice_span_pad_s) * fps));
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(first, 0); k <= last && k < static_cast<std::ptrdiff_t>(frames); ++k)
      g[static_cast<std::size_t>(k)] = 1.0f;
  };
  if (config.voice_spans_edges_only && !spans.empty())
    open(spans.front().start, spans.back().end);
  else
    for (const Phrase& p : spans) open(p.start, p.end);
  smooth(g, fps, config.attack_s, config.release_s, 1.0);
  return g;
}

// The envelopes of `out` bounded by the detector's spans.
void bound_by_spans(JawVoicing& out, const std::vector<Phrase>& spans, double fps, const JawVoicingConfig& config) {
  const std::vector<float> g = span_gate(spans, out.loud.size(), fps, config);
  for (std::size_t k = 0; k < g.size(); ++k) {
    out.loud[k] *= g[k];
    out.floor[k] *= g[k];
  }
}

// The envelopes from the audio features alone (jaw_voicing before the detector's bound).
JawVoicing voice_envelopes(const FrameFeatures& f, const FrameFeatures* voice, const JawVoicingConfig& config) {
  const std::size_t T = f.frames();
  if (voice && voice->frames() != T)
    throw UserError("jaw voicing: the voice's features have " + std::to_string(voice->frames()) + " frames, the song's " +
                    std::to_string(T));
  JawVoicing out{std::vector<float>(T, 0.0f), std::vector<float>(T, 0.0f)};
  const Envelopes raw = raw_envelopes(f, config);
  if (raw.loud.empty()) return out;  // digital silence throughout: nobody sings
  const Envelopes level = smoothed(raw, f.fps, config.release_s, config);
  if (voice) {
    out.liveliness = pitch_liveliness(*voice, config.live);
    out.live = live_weight(out.liveliness, config.live);
  }
  if (out.live <= 0.0) {
    out.loud = level.loud;
    for (std::size_t k = 0; k < T; ++k) out.floor[k] = static_cast<float>(config.open_fraction * level.sung[k]);
    return out;
  }
  const Envelopes live = smoothed(raw, f.fps, config.live_release_s, config);
  std::vector<float> gate = pitch_moving_share(*voice, config.live);
  for (float& g : gate) g = static_cast<float>(std::min(1.0, g / config.moving_full));
  smooth(gate, voice->fps, config.attack_s, config.live_release_s, 1.0);
  const std::vector<float> syllables = syllable_dynamics(*voice, config);
  const double w = out.live;
  for (std::size_t k = 0; k < T; ++k) {
    const double g = gate[k];
    out.loud[k] = static_cast<float>((1.0 - w) * level.loud[k] + w * live.loud[k] * g);
    out.floor[k] = static_cast<float>((1.0 - w) * config.open_fraction * level.sung[k] +
                                      w * config.live_open_fraction * live.sung[k] * g * syllables[k]);
  }
  return out;
}
}  // namespace

JawVoicing jaw_voicing(const FrameFeatures& f, const FrameFeatures* voice, const std::vector<Phrase>* voice_spans,
                       const JawVoicingConfig& config) {
  JawVoicing out = voice_envelopes(f, voice, config);
  if (voice_spans) bound_by_spans(out, *voice_spans, f.fps, config);
  return out;
}

void apply_jaw_voicing(MotionSequence& motion, const JawVoicing& voicing, double mean_opening) {
  if (voicing.loud.size() != motion.frames() || voicing.floor.size() != motion.frames())
    throw UserError("jaw voicing: " + std::to_string(voicing.loud.size()) + " envelope values for " +
                    std::to_string(motion.frames()) + " motion frames");
  const double mean = std::max(0.0, mean_opening);
  for (std::size_t k = 0; k < motion.frames(); ++k) {
    float* jaw = motion.jaw_pose.data() + 3 * k;
    const float open = voicing.loud[k];
    jaw[0] = open * std::max(jaw[0], static_cast<float>(voicing.floor[k] * mean));
    jaw[1] *= open;
    jaw[2] *= open;
  }
}

}  // namespace t2s
