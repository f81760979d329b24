#include "think2sing/synth/singer.h"

#include <cmath>
#include <cstdio>

namespace t2s {
namespace {

// RBJ audio-EQ-cookbook shelving biquad.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
  static Biquad shelf(bool high, double freq, double gain_db, int sr) {
    const double A = std::pow(10.0, gain_db / 40.0), w = 2 * M_PI * freq / sr, cw = std::cos(w), sw = std::sin(w);
    const double alpha = sw / 2 * std::sqrt(2.0), sq = 2 * std::sqrt(A) * alpha;
    Biquad q;
    double a0;
    if (high) {
      q.b0 = A * ((A + 1) + (A - 1) * cw + sq);
      q.b1 = -2 * A * ((A - 1) + (A + 1) * cw);
      q.b2 = A * ((A + 1) + (A - 1) * cw - sq);
      a0 = (A + 1) - (A - 1) * cw + sq;
      q.a1 = 2 * ((A - 1) - (A + 1) * cw);
      q.a2 = (A + 1) - (A - 1) * cw - sq;
    } else {
      q.b0 = A * ((A + 1) - (A - 1) * cw + sq);
      q.b1 = 2 * A * ((A - 1) - (A + 1) * cw);
      q.b2 = A * ((A + 1) - (A - 1) * cw - sq);
      a0 = (A + 1) + (A - 1) * cw + sq;
      q.a1 = -2 * ((A - 1) + (A + 1) * cw);
      q.a2 = (A + 1) + (A - 1) * cw - sq;
    }
    q.b0 /= a0, q.b1 /= a0, q.b2 /= a0, q.a1 /= a0, q.a2 /= a0;
    return q;
  }
  float operator()(float x) {
    double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return static_cast<float>(y);
  }
};

}  // namespace

std::vector<SingerProfile> make_singers(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x5167E75ull);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SingerProfile> singers;
  // Ranges spread over an octave and a half so that voices differ audibly even before timbre.
  const int ranges[] = {-5, 5, 0, 3, -3, 6, 2, -6, 4, -1, 1, -2};
  for (int i = 0; i < count; ++i) {
    SingerProfile s;
    s.id = i;
    char name[32];
    std::snprintf(name, sizeof name, "singer-%02d", i);
    s.name = name;
    s.transpose = ranges[i % 12] + (i >= 12 ? ((i / 12) % 2 ? 1 : -1) : 0);
    // Voice families in turn: the two Festival voices as they are, then an octave up with formants
    // raised by 17-22 % (the ratio between typical male and female formants).
    const int family = i % 4;
    s.voice = family % 2 == 0 ? "kal_diphone" : "ked_diphone";
    s.voice_name = std::string(family % 2 == 0 ? "kal" : "ked") + (family >= 2 ? "-high" : "");
    if (family >= 2) {
      s.pitch_shift = 12.0;
      s.formant_scale = 1.17 + 0.05 * u(rng);
    }
    s.tilt_db = -6.0 + 12.0 * u(rng);
    s.warmth_db = -3.0 + 9.0 * u(rng);
    s.breathiness = 0.3 * u(rng) * u(rng);
    s.dynamics_db = 2.5 + 4.0 * u(rng);
    s.expressiveness = 0.7 + 0.6 * u(rng);
    s.nod_degrees = 1.5 + 4.0 * u(rng);
    // Clear of the annotator's 10-degree floor: a sway is three or more excursions past 10 degrees on
    // alternate sides of the clip's median pose, and at 10-13 degrees a generated sway a few degrees
    // off centre was read as a one-sided turn (the eighth retrain: 53 of 123 held-out sways).
    s.sway_degrees = 13.0 + 4.0 * u(rng);
    s.sway_tendency = 0.15 + 0.5 * u(rng);
    s.smile_bias = -0.05 + 0.2 * u(rng);
    s.blink_rate = 8.0 + 16.0 * u(rng);
    s.turn_tendency = 0.1 + 0.35 * u(rng);
    singers.push_back(s);
  }
  return singers;
}

void color_voice(std::vector<float>& audio, int sr, const SingerProfile& s, std::mt19937_64& rng) {
  Biquad high = Biquad::shelf(true, 2000.0, s.tilt_db, sr);
  Biquad low = Biquad::shelf(false, 300.0, s.warmth_db, sr);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  float env = 0.0f, hp_prev_in = 0.0f, hp_prev_out = 0.0f;
  const float attack = 1.0f - std::exp(-1.0f / (0.005f * sr)), release = 1.0f - std::exp(-1.0f / (0.05f * sr));
  for (auto& x : audio) {
    float y = low(high(x));
    float a = std::abs(x);
    env += (a > env ? attack : release) * (a - env);
    // Breath: high-passed noise shaped by the voice's own envelope.
    float n = noise(rng);
    float hp = 0.95f * (hp_prev_out + n - hp_prev_in);
    hp_prev_in = n;
    hp_prev_out = hp;
    x = y + static_cast<float>(s.breathiness) * env * hp;
  }
}

}  // namespace t2s
