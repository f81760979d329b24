#include "think2sing/synth/accompaniment.h"

#include <algorithm>
#include <cmath>

namespace t2s {
namespace {

double midi_hz(double m) { return 440.0 * std::pow(2.0, (m - 69.0) / 12.0); }

void add_kick(std::vector<float>& out, double t0, int sr, float gain) {
  const int n = static_cast<int>(0.25 * sr);
  double phase = 0.0;
  for (int i = 0; i < n; ++i) {
    std::size_t k = static_cast<std::size_t>(t0 * sr) + i;
    if (k >= out.size()) break;
    double t = static_cast<double>(i) / sr;
    double f = 50.0 + 110.0 * std::exp(-t * 30.0);  // pitch sweep 160 -> 50 Hz
    phase += 2 * M_PI * f / sr;
    out[k] += gain * static_cast<float>(std::sin(phase) * std::exp(-t * 14.0));
  }
}

void add_noise_hit(std::vector<float>& out, double t0, int sr, float gain, double decay, double tone_hz, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int n = static_cast<int>(5.0 / decay * sr);
  float prev = 0.0f;
  for (int i = 0; i < n; ++i) {
    std::size_t k = static_cast<std::size_t>(t0 * sr) + i;
    if (k >= out.size()) break;
    double t = static_cast<double>(i) / sr;
    float noise = u(rng);
    float hp = noise - prev;  // crude high-pass: brighter for hats
    prev = noise;
    double tone = tone_hz > 0 ? 0.5 * std::sin(2 * M_PI * tone_hz * t) : 0.0;
    out[k] += gain * static_cast<float>((tone_hz > 0 ? noise : hp) * 0.7 + tone) * static_cast<float>(std::exp(-t * decay));
  }
}

}  // namespace

std::vector<float> render_accompaniment(const Score& s, const ScoreTiming& timing, int sr, std::mt19937_64& rng) {
  std::vector<float> out(static_cast<std::size_t>(std::ceil(timing.duration * sr)), 0.0f);
  const double beat = s.beat_seconds();
  const int bar = s.beats_per_bar;
  // Diatonic progressions (scale degrees of chord roots), one chord per bar.
  static const int major[][4] = {{0, 4, 5, 3}, {0, 3, 4, 0}, {0, 5, 3, 4}};
  static const int minor[][4] = {{0, 5, 2, 6}, {0, 3, 4, 0}, {0, 6, 5, 4}};
  std::uniform_int_distribution<int> pick(0, 2);
  const int* prog = s.minor ? minor[pick(rng)] : major[pick(rng)];
  const int scale_major[7] = {0, 2, 4, 5, 7, 9, 11}, scale_minor[7] = {0, 2, 3, 5, 7, 8, 10};
  const int* scale = s.minor ? scale_minor : scale_major;
  auto degree_midi = [&](int base, int deg) { return base + scale[deg % 7] + 12 * (deg / 7); };
  for (std::size_t b = 0; b < timing.beat_times.size(); ++b) {
    const double t = timing.beat_times[b];
    const int in_bar = static_cast<int>(b % bar);
    // Drums.
    if (in_bar == 0 || (bar == 4 && in_bar == 2)) add_kick(out, t, sr, in_bar == 0 ? 0.9f : 0.7f);
    if ((bar == 4 && (in_bar == 1 || in_bar == 3)) || (bar == 3 && in_bar != 0)) {
      add_noise_hit(out, t, sr, bar == 4 ? 0.35f : 0.2f, 18.0, 190.0, rng);
    }
    add_noise_hit(out, t, sr, 0.08f, 60.0, 0.0, rng);
    add_noise_hit(out, t + beat / 2, sr, 0.05f, 60.0, 0.0, rng);
    // Bass and chords, per bar.
    if (in_bar != 0) continue;
    const int root_deg = prog[(b / bar) % 4];
    const int bass_midi = degree_midi(s.tonic_midi - 24, root_deg);
    const int chord[3] = {degree_midi(s.tonic_midi, root_deg), degree_midi(s.tonic_midi, root_deg + 2),
                          degree_midi(s.tonic_midi, root_deg + 4)};
    const std::size_t start = static_cast<std::size_t>(t * sr);
    const std::size_t len = static_cast<std::size_t>(bar * beat * sr);
    for (std::size_t i = 0; i < len && start + i < out.size(); ++i) {
      const double tt = static_cast<double>(i) / sr;
      const double beat_pos = std::fmod(tt, beat) / beat;
      // Bass: a plucked note on every beat of the bar.
      double bass = std::sin(2 * M_PI * midi_hz(bass_midi) * tt) * std::exp(-beat_pos * beat * 6.0);
      // Pad: three soft partials per chord note with slow attack and release.
      double env = std::min(1.0, tt / 0.08) * std::min(1.0, (len - i) / (0.05 * sr));
      double pad = 0.0;
      for (int c : chord) {
        double f = midi_hz(c);
        pad += std::sin(2 * M_PI * f * tt) + 0.3 * std::sin(4 * M_PI * f * tt) + 0.1 * std::sin(6 * M_PI * f * tt);
      }
      out[start + i] += static_cast<float>(0.3 * bass + 0.05 * env * pad);
    }
  }
  float peak = 0.0f;
  for (float v : out) peak = std::max(peak, std::abs(v));
  if (peak > 0) {
    for (auto& v : out) v *= 0.5f / peak;
  }
  return out;
}

std::vector<float> mix_tracks(const std::vector<float>& vocal, const std::vector<float>& acc, double acc_db) {
  auto rms = [](const std::vector<float>& x) {
    double s = 0.0;
    std::size_t n = 0;
    for (float v : x) {
      if (std::abs(v) > 1e-4f) {
        s += v * v;
        ++n;
      }
    }
    return n ? std::sqrt(s / n) : 0.0;
  };
  const double rv = rms(vocal), ra = rms(acc);
  const double g = ra > 0 ? rv / ra * std::pow(10.0, -acc_db / 20.0) : 0.0;
  std::vector<float> out(std::max(vocal.size(), acc.size()), 0.0f);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = (i < vocal.size() ? vocal[i] : 0.0f) + static_cast<float>(g) * (i < acc.size() ? acc[i] : 0.0f);
  }
  float peak = 0.0f;
  for (float v : out) peak = std::max(peak, std::abs(v));
  if (peak > 0) {
    for (auto& v : out) v *= 0.9f / peak;
  }
  return out;
}

}  // namespace t2s
