#include "think2sing/motion/articulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"

namespace t2s {
namespace {

// What one viseme asks of the mouth at full amplitude. jaw: ARKit JawOpen; seal: the share of the
// opening the lips close; the rest: ARKit weights. Sung vowels open about twice as wide as spoken
// ones (docs/MODEL.md, "The mouth sings the words"); consonants are brief constrictions that raise
// the jaw between two vowels (alveolars and sibilants nearly shut it, velars less).
struct Target {
  float jaw, seal, funnel, pucker, stretch, roll_lower, press;
};
constexpr std::array<Target, kNumVisemes> kTargets = {{
    /* sil */ {0.00f, 0.0f, 0.00f, 0.00f, 0.00f, 0.0f, 0.0f},
    /* PP  */ {0.08f, 1.0f, 0.00f, 0.00f, 0.00f, 0.0f, 0.3f},
    /* FF  */ {0.08f, 0.0f, 0.00f, 0.00f, 0.00f, 0.5f, 0.0f},
    /* TH  */ {0.10f, 0.0f, 0.00f, 0.00f, 0.05f, 0.0f, 0.0f},
    /* DD  */ {0.07f, 0.0f, 0.00f, 0.00f, 0.05f, 0.0f, 0.0f},
    /* kk  */ {0.12f, 0.0f, 0.00f, 0.00f, 0.00f, 0.0f, 0.0f},
    /* CH  */ {0.07f, 0.0f, 0.40f, 0.20f, 0.00f, 0.0f, 0.0f},
    /* SS  */ {0.05f, 0.0f, 0.00f, 0.00f, 0.15f, 0.0f, 0.0f},
    /* nn  */ {0.08f, 0.0f, 0.00f, 0.00f, 0.00f, 0.0f, 0.0f},
    /* RR  */ {0.12f, 0.0f, 0.20f, 0.25f, 0.00f, 0.0f, 0.0f},
    /* aa  */ {0.70f, 0.0f, 0.00f, 0.00f, 0.00f, 0.0f, 0.0f},
    /* E   */ {0.45f, 0.0f, 0.00f, 0.00f, 0.15f, 0.0f, 0.0f},
    /* ih  */ {0.28f, 0.0f, 0.00f, 0.00f, 0.30f, 0.0f, 0.0f},
    /* oh  */ {0.50f, 0.0f, 0.55f, 0.30f, 0.00f, 0.0f, 0.0f},
    /* ou  */ {0.30f, 0.0f, 0.35f, 0.75f, 0.00f, 0.0f, 0.0f},
}};
bool lip_viseme(Viseme v) { return v == Viseme::kPP || v == Viseme::kFF; }

// Per phone: how far its vowel opens (1 = the table), from the voice's loudness share within the
// song's voiced frames and its pitch against the line's median.
std::vector<double> amplitudes(const ArticulationInput& in, const FrameFeatures& voice, const ArticulationConfig& c) {
  std::vector<double> amp(in.phones.size(), 1.0);
  const std::size_t T = voice.frames();
  if (T == 0) return amp;
  std::vector<double> levels;
  for (std::size_t k = 0; k < T; ++k)
    if (voice.f0_hz[k] > 0.0f) levels.push_back(voice.loudness_dbfs[k]);
  if (levels.size() < 4) return amp;
  const double lo = percentile(levels, 0.10), hi = percentile(levels, 0.95);
  // the median pitch of each line's voiced frames
  std::vector<double> line_median(in.lines.size(), 0.0);
  for (std::size_t l = 0; l < in.lines.size(); ++l) {
    std::vector<double> st;
    for (std::size_t k = 0; k < T; ++k) {
      const double t = voice.time(k);
      if (t >= in.lines[l].first && t <= in.lines[l].second && voice.f0_hz[k] > 0.0f) st.push_back(std::log2(voice.f0_hz[k]));
    }
    line_median[l] = st.empty() ? 0.0 : percentile(st, 0.5);
  }
  for (std::size_t i = 0; i < in.phones.size(); ++i) {
    const TimedPhone& p = in.phones[i];
    if (!p.vowel) continue;
    double loud = -1e9, octave = 0.0;
    int n = 0;
    for (auto k = static_cast<std::size_t>(std::max(0.0, std::floor(p.start * voice.fps)));
         k < T && voice.time(k) <= p.end; ++k) {
      loud = std::max(loud, double(voice.loudness_dbfs[k]));
      if (voice.f0_hz[k] > 0.0f && p.line >= 0 && static_cast<std::size_t>(p.line) < line_median.size() &&
          line_median[static_cast<std::size_t>(p.line)] > 0.0) {
        octave += std::log2(voice.f0_hz[k]) - line_median[static_cast<std::size_t>(p.line)];
        ++n;
      }
    }
    const double share = hi > lo ? std::clamp((loud - lo) / (hi - lo), 0.0, 1.0) : 1.0;
    const double pitch = n ? std::clamp(octave / n, -0.5, 1.0) : 0.0;
    amp[i] = std::clamp((1.0 - c.loud_gain + c.loud_gain * share) * (1.0 + c.pitch_gain * pitch), 0.3, c.max_amplitude);
  }
  return amp;
}

double distance(double t, const TimedPhone& p) { return t < p.start ? p.start - t : t > p.end ? t - p.end : 0.0; }


}  // namespace

ArticulationTrack articulation_track(const ArticulationInput& in, const FrameFeatures& voice, std::size_t T, double fps,
                                     const ArticulationConfig& c, const std::vector<float>& gate) {
  if (!gate.empty() && gate.size() != T)
    throw UserError("articulation: a gate of " + std::to_string(gate.size()) + " frames for " + std::to_string(T));
  ArticulationTrack tr;
  for (auto* v : {&tr.jaw_open, &tr.seal, &tr.funnel, &tr.pucker, &tr.stretch, &tr.roll_lower, &tr.press, &tr.coverage,
                  &tr.in_line})
    v->assign(T, 0.0f);
  if (fps <= 0) return tr;
  const std::vector<double> amp = amplitudes(in, voice, c);
  const double reach = 6.0 * c.decay_s;  // phones further than this pull nothing worth counting
  std::size_t first = 0;
  for (std::size_t k = 0; k < T; ++k) {
    const double t = static_cast<double>(k) / fps;
    // inside a line: 1, fading out over rest_fade_s
    double line_dist = 1e9;
    for (const auto& l : in.lines) line_dist = std::min(line_dist, t < l.first ? l.first - t : t > l.second ? t - l.second : 0.0);
    tr.in_line[k] = static_cast<float>(std::clamp(1.0 - line_dist / c.rest_fade_s, 0.0, 1.0));
    while (first < in.phones.size() && in.phones[first].end < t - reach) ++first;
    double w_sum = 0.0, lip_sum = 0.0, nearest = reach;
    std::array<double, 7> acc{}, lip_acc{};
    for (std::size_t i = first; i < in.phones.size() && in.phones[i].start <= t + reach; ++i) {
      const TimedPhone& p = in.phones[i];
      nearest = std::min(nearest, distance(t, p));
      const Target& g = kTargets[static_cast<std::size_t>(p.viseme)];
      const double fall = std::exp(-distance(t, p) / c.decay_s);
      const double a = p.vowel ? amp[i] : 1.0;
      const double w = fall * (p.vowel ? 1.0 : c.consonant_dominance);      // the jaw's dominance
      const double wl = fall * (lip_viseme(p.viseme) ? c.lip_dominance : 1.0);  // the lips'
      const std::array<double, 7> v = {g.jaw * a, g.seal, g.funnel, g.pucker, g.stretch, g.roll_lower, g.press};
      acc[0] += w * v[0];
      for (std::size_t j = 1; j < 7; ++j) lip_acc[j] += wl * v[j];
      w_sum += w;
      lip_sum += wl;
    }
    const double cover = w_sum / (w_sum + c.rest_dominance);
    tr.coverage[k] = static_cast<float>(cover * std::max<double>(tr.in_line[k], 0.0));
    if (w_sum <= 0.0) continue;
    // between phones (a rest, a breath, after the line's last note) the closed mouth pulls too
    const double rest = c.silence_dominance * (1.0 - std::exp(-nearest / c.decay_s));
    tr.jaw_open[k] = static_cast<float>(acc[0] / (w_sum + rest) * cover * (gate.empty() ? 1.0f : gate[k]));
    tr.seal[k] = static_cast<float>(lip_acc[1] / lip_sum);
    tr.funnel[k] = static_cast<float>(lip_acc[2] / lip_sum * cover);
    tr.pucker[k] = static_cast<float>(lip_acc[3] / lip_sum * cover);
    tr.stretch[k] = static_cast<float>(lip_acc[4] / lip_sum * cover);
    tr.roll_lower[k] = static_cast<float>(lip_acc[5] / lip_sum * cover);
    tr.press[k] = static_cast<float>(lip_acc[6] / lip_sum * cover);
  }
  // a bilabial seals the frame nearest its middle (and every frame inside it), whatever its neighbours ask
  for (const auto& p : in.phones) {
    if (p.viseme != Viseme::kPP) continue;
    const auto mid = static_cast<std::size_t>(std::lround(0.5 * (p.start + p.end) * fps));
    const auto lo = static_cast<std::size_t>(std::ceil(p.start * fps)), hi = static_cast<std::size_t>(std::floor(p.end * fps));
    for (std::size_t k = std::min(lo, mid); k <= std::max(hi, mid) && k < T; ++k) tr.seal[k] = 1.0f;
  }
  return tr;
}

void apply_articulation(MotionSequence& m, const ArticulationTrack& tr) {
  const std::size_t T = m.frames();
  if (tr.jaw_open.size() != T)
    throw UserError("articulation: " + std::to_string(tr.jaw_open.size()) + " frames for a motion of " + std::to_string(T));
  const int close = m.expression_index("mouthClose"), funnel = m.expression_index("mouthFunnel"),
            pucker = m.expression_index("mouthPucker"), stretch_l = m.expression_index("mouthStretchLeft"),
            stretch_r = m.expression_index("mouthStretchRight"), roll = m.expression_index("mouthRollLower"),
            press_l = m.expression_index("mouthPressLeft"), press_r = m.expression_index("mouthPressRight");
  const std::size_t E = m.num_expressions;
  for (std::size_t k = 0; k < T; ++k) {
    const float c = tr.coverage[k], rest = tr.in_line[k];
    float* jaw = m.jaw_pose.data() + 3 * k;
    // inside a line the layer's opening where it has phones, the audio's elsewhere; outside, closed
    const float audio_jaw = jaw[0] * rest;
    const float open = c * tr.jaw_open[k] + (1.0f - c) * audio_jaw / kLiveLinkJawOpenRadians;
    jaw[0] = open * kLiveLinkJawOpenRadians;
    jaw[1] *= rest;
    jaw[2] *= rest;
    float* e = m.expression.data() + k * E;
    auto set = [&](int ch, float value) {
      if (ch < 0) return;
      e[ch] = value + (1.0f - c) * e[ch] * rest;
    };
    set(close, c > 0.0f ? tr.seal[k] * std::max(0.0f, open) : 0.0f);  // the lips' seal: a share of the opening
    set(funnel, tr.funnel[k]);
    set(pucker, tr.pucker[k]);
    set(stretch_l, tr.stretch[k]);
    set(stretch_r, tr.stretch[k]);
    set(roll, tr.roll_lower[k]);
    set(press_l, tr.press[k]);
    set(press_r, tr.press[k]);
  }
}

}  // namespace t2s
