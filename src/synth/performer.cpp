#include "think2sing/synth/performer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "think2sing/annotate/face-signals.h"
#include "think2sing/motion/articulation.h"

namespace t2s {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Heights of a smile, frown or brow movement (blendshape weight), by the intensity drawn for it: the
// annotator calls a rise above 0.25 an event and above 0.5 "strongly" (annotate/annotator.h), so
// slight ones rise to the middle of that band, strong ones 0.72-0.95, clear of both thresholds.
// The slight heights are set per movement by the Action Unit the annotator measures for them (30
// held-out songs of the 330-song corpus, weights 0.28-0.38 for all three): singing adds about 0.08 to
// a frown's AU (median 0.41, up to 0.47, so a model's small overshoot read as "strongly"), a brow
// raise's AU is its weight (median 0.34, near the 0.25 floor). Frowns now rise 0.24-0.32 and the
// brows 0.31-0.41, so both land near 0.37, the band's middle; a smile (median 0.41) is left as it was.
// With the singing mouth (the articulation layer, 2026-12-24) singing adds less to a frown's AU (about
// 0.05: the thirteenth retrain's corpus, frowns at 0.24-0.32, had slight frowns rising 0.330 on the corpus
// test's 12 songs), so frowns now rise 0.285-0.365 to land near 0.375 again.
struct HeightRange {
  double low, high;
  double draw(double unit) const { return low + (high - low) * unit; }
};
constexpr HeightRange kSlightExpression{0.28, 0.38};  // smiles
constexpr HeightRange kSlightFrown{0.285, 0.365};
constexpr HeightRange kSlightBrow{0.31, 0.41};
constexpr HeightRange kStrongExpression{0.72, 0.95};

// A second-order critically damped follower of a target curve (natural frequency `hz`).
std::vector<float> follow(const std::vector<float>& target, double hz, double fps) {
  std::vector<float> out(target.size());
  const double w = 2 * M_PI * hz;
  const int sub = 8;
  const double dt = 1.0 / (fps * sub);
  double x = target.empty() ? 0.0 : target[0], v = 0.0;
  for (std::size_t t = 0; t < target.size(); ++t) {
    for (int k = 0; k < sub; ++k) {
      double a = w * w * (target[t] - x) - 2 * w * v;
      v += a * dt;
      x += v * dt;
    }
    out[t] = static_cast<float>(x);
  }
  return out;
}

// Raised-cosine window: 0 outside [a, b], 1 inside with ramps of `ramp` seconds.
double window(double t, double a, double b, double ramp) {
  if (t <= a - ramp || t >= b + ramp) return 0.0;
  if (t < a) return 0.5 - 0.5 * std::cos(M_PI * (t - (a - ramp)) / ramp);
  if (t > b) return 0.5 + 0.5 * std::cos(M_PI * (t - b) / ramp);
  return 1.0;
}

// eyeBlink weights that give a squint (5 mm) and a closure (2 mm) on this head, found by bisection.
struct EyeWeights {
  float squint = 0.5f, close = 0.8f;
};
EyeWeights calibrate_eyes(const HeadModel& head) {
  static std::mutex mutex;
  static std::map<const HeadModel*, EyeWeights> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(&head); it != cache.end()) return it->second;
  const auto& names = head.expression_names();
  auto idx = [&](const char* n) {
    auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  EyeWeights w;
  int l = idx("eyeBlinkLeft"), r = idx("eyeBlinkRight");
  if (l >= 0 && r >= 0) {
    std::vector<float> verts(head.num_vertices() * 3), lm(kNumLandmarks * 3), expr(head.num_expressions());
    auto gap_mm = [&](float weight) {
      std::fill(expr.begin(), expr.end(), 0.0f);
      expr[l] = expr[r] = weight;
      head.vertices(HeadPose{}, expr.data(), expr.size(), nullptr, 0, verts.data());
      head.landmarks68(verts.data(), lm.data());
      return eyelid_gap(lm.data()) * 1000.0f;
    };
    auto solve = [&](float target_mm) {
      float lo = 0.0f, hi = 1.0f;
      for (int it = 0; it < 24; ++it) {
        float mid = 0.5f * (lo + hi);
        (gap_mm(mid) > target_mm ? lo : hi) = mid;
      }
      return 0.5f * (lo + hi);
    };
    w.squint = solve(5.0f);
    w.close = solve(1.8f);
  }
  cache[&head] = w;
  return w;
}

}  // namespace

double emotion_gain_db(Emotion e, const SingerProfile& s) {
  switch (e) {
    case Emotion::kJoyful: return 0.6 * s.dynamics_db;
    case Emotion::kAngry: return 1.0 * s.dynamics_db;
    case Emotion::kHopeful: return 0.3 * s.dynamics_db;
    case Emotion::kTender: return -0.7 * s.dynamics_db;
    case Emotion::kSad: return -0.9 * s.dynamics_db;
    case Emotion::kNeutral: return 0.0;
  }
  return 0.0;
}

MotionSequence perform(const Score& score, const ScoreTiming& timing, const std::vector<float>& vocal, int sr,
                       const SingerProfile& singer, const HeadModel& head, std::mt19937_64& rng, float fps) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(std::ceil(timing.duration * fps));
  const double ex = singer.expressiveness;
  auto frame_time = [fps](std::size_t t) { return static_cast<double>(t) / fps; };
  auto frames_of = [&](double a, double b) {
    std::size_t fa = static_cast<std::size_t>(std::max(0.0, std::floor(a * fps)));
    std::size_t fb = static_cast<std::size_t>(std::clamp(std::ceil(b * fps), 0.0, static_cast<double>(n)));
    return std::make_pair(std::min(fa, n), fb);
  };

  // Loudness per frame from the vocal: RMS dB, normalised to the top 30 dB of the song.
  std::vector<float> loud(n, 0.0f);
  std::vector<double> db(n, -200.0);
  {
    const std::size_t hop = static_cast<std::size_t>(sr / fps);
    double max_db = -200.0;
    for (std::size_t t = 0; t < n; ++t) {
      double s = 0.0;
      std::size_t c = 0;
      for (std::size_t i = t * hop; i < std::min(vocal.size(), (t + 1) * hop); ++i, ++c) s += vocal[i] * vocal[i];
      if (c) db[t] = 10.0 * std::log10(s / c + 1e-12);
      max_db = std::max(max_db, db[t]);
    }
    for (std::size_t t = 0; t < n; ++t) loud[t] = static_cast<float>(std::clamp((db[t] - (max_db - 30.0)) / 30.0, 0.0, 1.0));
  }
  auto mean_loud = [&](double a, double b) {
    auto [fa, fb] = frames_of(a, b);
    double s = 0.0;
    for (std::size_t t = fa; t < fb; ++t) s += loud[t];
    return fb > fa ? s / (fb - fa) : 0.0;
  };

  // Target channels by ARKit name (missing names in a head are simply not driven).
  const auto& names = head.expression_names();
  std::map<std::string, std::vector<float>> target;
  auto ch = [&](const std::string& name) -> std::vector<float>* {
    if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
    auto& v = target[name];
    if (v.empty()) v.assign(n, 0.0f);
    return &v;
  };
  // Raise a channel to at least `value` over [a, b] with ramps (max-combining keeps events clean).
  auto hold = [&](const std::string& name, double a, double b, double value, double ramp) {
    auto* c = ch(name);
    if (!c || value <= 0) return;
    auto [fa, fb] = frames_of(a - ramp, b + ramp);
    for (std::size_t t = fa; t < fb; ++t) {
      (*c)[t] = std::max((*c)[t], static_cast<float>(value * window(frame_time(t), a, b, ramp)));
    }
  };
  auto hold_pair = [&](const std::string& stem, double a, double b, double value, double ramp) {
    hold(stem + "Left", a, b, value, ramp);
    hold(stem + "Right", a, b, value, ramp);
  };
  std::vector<float> pitch(n, 0.0f), yaw(n, 0.0f), roll(n, 0.0f);  // held head targets, degrees
  auto hold_head = [&](std::vector<float>& axis, double a, double b, double degrees, double ramp) {
    auto [fa, fb] = frames_of(a - ramp, b + ramp);
    for (std::size_t t = fa; t < fb; ++t) axis[t] += static_cast<float>(degrees * window(frame_time(t), a, b, ramp));
  };

  // --- Mouth: the articulation layer (motion/articulation.h) on the phones Festival sings, at the
  // score's notes: a singer's jaw (open vowels on loud or high notes near JawOpen 0.5-0.8, closures
  // between syllables, bilabials sealed), wider for an expressive singer. The same layer shapes the
  // mouth at inference from the lyrics, so the corpus teaches the generator's audio-only mouth what
  // the words ask. Its voice: the vocal's loudness and the score's pitch.
  const auto& notes = timing.notes;
  struct LineSpan {
    double start = 1e9, end = 0.0;  // first note's start, last note's end
    int peak_midi = -1;             // -1: the line has no notes
  };
  std::vector<LineSpan> spans(score.lines.size());
  for (const auto& note : notes) {
    auto& span = spans[static_cast<std::size_t>(note.line)];
    span.start = std::min(span.start, note.start);
    span.end = std::max(span.end, note.end);
    span.peak_midi = std::max(span.peak_midi, note.midi);
  }
  ArticulationTrack mouth;
  {
    FrameFeatures voice;
    voice.fps = fps;
    voice.f0_hz.assign(n, 0.0f);
    voice.loudness_dbfs.assign(db.begin(), db.end());
    for (const auto& note : notes) {
      auto [fa, fb] = frames_of(note.start, note.end);
      for (std::size_t t = fa; t < fb; ++t) voice.f0_hz[t] = static_cast<float>(440.0 * std::pow(2.0, (note.midi - 69) / 12.0));
    }
    ArticulationInput in;
    in.phones = score_phones(score, timing);
    for (const auto& span : spans)
      if (span.end > span.start) in.lines.emplace_back(span.start, span.end);
    mouth = articulation_track(in, voice, n, fps);
    for (auto& j : mouth.jaw_open) j *= static_cast<float>(0.8 + 0.3 * ex);
    // the lower lip follows the jaw down
    for (const char* side : {"mouthLowerDownLeft", "mouthLowerDownRight"})
      if (auto* c = ch(side))
        for (std::size_t t = 0; t < n; ++t) (*c)[t] = 0.35f * mouth.jaw_open[t];
  }

  // --- Lines: emotion-driven smiles, frowns and brows; pitch leaps and climaxes; eyes; head.
  const EyeWeights eyes = calibrate_eyes(head);
  const double beat = score.beat_seconds();
  for (std::size_t li = 0; li < score.lines.size(); ++li) {
    const auto& line = score.lines[li];
    const double ls = spans[li].start, le = spans[li].end;
    const int peak_midi = spans[li].peak_midi;
    if (peak_midi < 0) continue;
    const Emotion e = line.emotion;
    const double vary = 0.8 + 0.4 * u(rng);
    // The mouth's emotion: a smile or a frown, slight or strong. Its height comes from the drawn
    // intensity, not from a continuous scale of emotion x expressiveness: a continuous height
    // straddled the annotator's "strongly" threshold, so the corpus' "smile slightly" events
    // peaked at 0.59 and its "strongly" ones at 0.81, and a model trained on it drew both alike.
    // Its intensity is drawn first (strong with a probability set by the emotion, or below by the
    // leap, scaled by the singer's expressiveness), then its height in that intensity's range.
    auto drawn_height = [&](double strong_share, const HeightRange& slight) {
      return u(rng) < std::clamp(strong_share * ex, 0.0, 0.9) ? kStrongExpression.draw(u(rng)) : slight.draw(u(rng));
    };
    double smile = 0.0, frown = 0.0, strong_share = 0.0;
    switch (e) {
      case Emotion::kJoyful: smile = 1.0, strong_share = 0.7; break;
      case Emotion::kHopeful: smile = 1.0, strong_share = 0.45; break;
      case Emotion::kTender: smile = 1.0, strong_share = 0.2; break;
      case Emotion::kSad: frown = 1.0, strong_share = 0.5; break;
      case Emotion::kAngry: frown = 1.0, strong_share = 0.35; break;
      case Emotion::kNeutral: break;
    }
    const double height = drawn_height(strong_share, frown > 0.0 ? kSlightFrown : kSlightExpression);
    // A neutral line keeps the singer's resting smile (or none): below the annotator's threshold.
    smile = e == Emotion::kNeutral ? std::max(0.0, singer.smile_bias) : smile * height;
    frown *= height;
    hold_pair("mouthSmile", ls - 0.3, le + 0.3, smile, 0.4);
    hold_pair("cheekSquint", ls - 0.3, le + 0.3, 0.3 * smile, 0.4);
    hold_pair("mouthFrown", ls - 0.2, le + 0.3, frown, 0.4);
    // The brows the same way.
    if (e == Emotion::kSad) {
      hold("browInnerUp", ls, le, drawn_height(0.5, kSlightBrow), 0.4);
    } else if (e == Emotion::kAngry) {
      hold_pair("browDown", ls, le, drawn_height(0.7, kSlightBrow), 0.35);
      hold_pair("noseSneer", ls, le, 0.3 * vary, 0.35);
    } else if (e == Emotion::kTender) {
      hold("browInnerUp", ls, le, kSlightBrow.draw(u(rng)), 0.4);
    }
    const double emph = (e == Emotion::kJoyful || e == Emotion::kAngry || e == Emotion::kHopeful) ? 1.25 : 0.8;
    int prev_midi = -1;
    for (const auto& note : notes) {
      if (note.line != static_cast<int>(li)) continue;
      const double dur = note.end - note.start, l = mean_loud(note.start, note.end);
      // Brows up on upward leaps; stronger for bigger leaps and emphatic lines.
      if (prev_midi >= 0 && note.midi - prev_midi >= 4 && e != Emotion::kAngry) {
        const double amp = drawn_height(std::min(0.8, 0.15 + 0.1 * (note.midi - prev_midi - 4)) * emph, kSlightBrow);
        hold("browInnerUp", note.start - 0.1, std::max(note.end, note.start + 0.4), amp, 0.15);
        hold_pair("browOuterUp", note.start - 0.1, std::max(note.end, note.start + 0.4), amp * 0.8, 0.15);
      }
      prev_midi = note.midi;
      const bool climax = note.midi >= peak_midi - 1 && l > 0.75 && dur >= 0.45;
      // Wide eyes also on some loud held notes of bright or angry lines, not only at the climax.
      const bool bright = e == Emotion::kJoyful || e == Emotion::kHopeful || e == Emotion::kAngry;
      if (!climax && bright && l > 0.7 && dur >= 0.5 && u(rng) < 0.35) {
        hold_pair("eyeWide", note.start - 0.05, note.end, (0.5 + 0.3 * u(rng)) * ex, 0.12);
      }
      if (climax) {
        hold_pair("eyeWide", note.start - 0.05, note.end, 0.75 * ex, 0.12);
        hold("browInnerUp", note.start - 0.05, note.end, drawn_height(0.4 * emph, kSlightBrow), 0.15);
        if ((e == Emotion::kJoyful || e == Emotion::kHopeful) && dur >= 0.6) hold_head(pitch, note.start, note.end, -12.0 * ex, 0.3);
      } else if (dur >= 0.8 && l < 0.6) {
        // Soft sustained note: close the eyes on tender, sad or calm lines, else squint on some of
        // them (squints were 85 % of the eye events when every soft note squinted).
        const bool close = (e == Emotion::kTender || e == Emotion::kSad || e == Emotion::kNeutral) && dur >= 1.0 && u(rng) < 0.6;
        // Lid weights calibrated on this head to a 5 mm (squint) or 1.8 mm (closed) gap.
        if (close || u(rng) < 0.45) hold_pair("eyeBlink", note.start + 0.08, note.end, close ? eyes.close : eyes.squint, 0.1);
      }
    }
    // Head: a turn held over the line, or a tilt at the phrase end; angry lines sometimes drop.
    if (u(rng) < singer.turn_tendency) {
      // 11-18 degrees: over the annotator's 10-degree floor, and with sway and drift the corpus' yaw
      // stays under about 20 at the 99th percentile (17.8 on 40 songs), near the generator's neck
      // limit (knee 18, at most 25).
      double deg = (11.0 + 7.0 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0);
      hold_head(yaw, ls + 0.2, le, deg, 0.45);
    }
    if (u(rng) < 0.45) {
      double deg = (11.0 + 5.0 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0);
      hold_head(roll, std::max(ls, le - 1.3), le + 0.4, deg, 0.35);
    }
    if (e == Emotion::kAngry && u(rng) < 0.5) hold_head(pitch, ls + 0.3, le, 12.0 + 4.0 * u(rng), 0.35);
  }

  // A closed-lips smile while the voice rests for 2 s or more (intro, a long rest or bridge, outro)
  // next to a joyful, hopeful or tender line: its own event, apart from the sung smiles. (Held from a
  // line's end into the short breath after it, it merged with the line's smile, and the issue-19
  // corpus had one closed-lips smile in 3,112 mouth events.)
  {
    auto warm = [&](std::size_t li) {
      const Emotion e = score.lines[li].emotion;
      return e == Emotion::kJoyful || e == Emotion::kHopeful || e == Emotion::kTender;
    };
    auto smile_between = [&](double a, double b, bool bright) {
      if (b - a >= 2.0 && bright && u(rng) < 0.6) {
        const bool strong = u(rng) < 0.5;
        hold_pair("mouthSmile", a + 0.5, b - 0.3, (strong ? kStrongExpression : kSlightExpression).draw(u(rng)), 0.25);
      }
    };
    if (!score.lines.empty() && spans.front().end > 0.0) {
      smile_between(0.0, spans.front().start - 0.3, warm(0));
      for (std::size_t li = 0; li + 1 < score.lines.size(); ++li)
        smile_between(spans[li].end + 0.8, spans[li + 1].start - 0.3, warm(li) || warm(li + 1));
      smile_between(spans.back().end + 0.8, timing.duration, warm(score.lines.size() - 1));
    }
  }

  // Natural blinks (Poisson), skipped while the eyes are already narrowed.
  {
    auto* bl = ch("eyeBlinkLeft");
    double t = 0.5 + u(rng) * 2.0;
    while (t < timing.duration - 0.3) {
      std::size_t f = static_cast<std::size_t>(t * fps);
      if (!bl || f >= n || (*bl)[f] < 0.05f) hold_pair("eyeBlink", t, t + 0.06 + 0.06 * u(rng), 1.0, 0.05);
      t += -std::log(1.0 - u(rng)) * 60.0 / singer.blink_rate + 0.3;
    }
  }

  MotionSequence m = MotionSequence::zeros(n, head.num_expressions(), fps, head.id());
  m.expression_names = names;
  // Expression channels: smoothed targets. Fast for lips and lids, slower for brows and smiles.
  for (auto& [name, curve] : target) {
    double hz = 4.0;
    if (name.rfind("eyeBlink", 0) == 0) hz = 9.0;
    else if (name.rfind("mouthSmile", 0) == 0 || name.rfind("mouthFrown", 0) == 0 || name.rfind("cheek", 0) == 0) hz = 1.6;
    else if (name.rfind("brow", 0) == 0) hz = 2.5;
    else if (name.rfind("mouth", 0) == 0) hz = 6.0;
    auto smooth = follow(curve, hz, fps);
    std::size_t col = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    for (std::size_t t = 0; t < n; ++t) m.expression[t * m.num_expressions + col] = std::clamp(smooth[t], 0.0f, 1.0f);
  }
  apply_articulation(m, mouth);

  // Head: held targets smoothed, plus beat-locked nods/sways (extremes, hence speed minima, on
  // the beats: a*cos(pi*t/beat) has zero velocity at every beat) and slow idle noise.
  auto pitch_s = follow(pitch, 1.8, fps), yaw_s = follow(yaw, 1.5, fps), roll_s = follow(roll, 1.5, fps);
  std::vector<double> sway_env(n, 0.0), nod_env(n, 0.0);
  for (std::size_t li = 0; li < score.lines.size(); ++li) {
    double ls = 1e9, le = 0.0;
    for (const auto& note : notes)
      if (note.line == static_cast<int>(li)) ls = std::min(ls, note.start), le = std::max(le, note.end);
    if (le <= 0) continue;
    const Emotion e = score.lines[li].emotion;
    const double arousal = (e == Emotion::kJoyful || e == Emotion::kAngry) ? 1.3 : (e == Emotion::kSad ? 0.6 : 1.0);
    const bool sways = u(rng) < singer.sway_tendency * (e == Emotion::kAngry ? 0.3 : 1.0);
    for (std::size_t t = 0; t < n; ++t) {
      double w = window(frame_time(t), ls, le, 0.5);
      nod_env[t] = std::max(nod_env[t], arousal * w);
      if (sways) sway_env[t] = std::max(sway_env[t], w);
    }
  }
  double nx = 0, ny = 0, nz = 0;
  const double k = std::exp(-1.0 / (0.8 * fps));
  for (std::size_t t = 0; t < n; ++t) {
    double s = frame_time(t);
    double osc = std::cos(M_PI * s / beat);
    nx = k * nx + (1 - k) * gauss(rng) * 4.0;
    ny = k * ny + (1 - k) * gauss(rng) * 4.0;
    nz = k * nz + (1 - k) * gauss(rng) * 4.0;
    double p = pitch_s[t] + singer.nod_degrees * (0.4 + 0.6 * nod_env[t]) * osc + nx;
    // A sway gives way to a held turn, so the two never add up past the turn itself.
    const double turn_room = std::max(0.0, 1.0 - std::abs(yaw_s[t]) / 12.0);
    double y = yaw_s[t] + singer.sway_degrees * sway_env[t] * turn_room * osc + ny;
    double r = roll_s[t] + 0.25 * singer.sway_degrees * sway_env[t] * osc + nz;
    m.neck_pose[3 * t + 0] = static_cast<float>(p * kDeg);
    m.neck_pose[3 * t + 1] = static_cast<float>(y * kDeg);
    m.neck_pose[3 * t + 2] = static_cast<float>(r * kDeg);
  }
  return m;
}

}  // namespace t2s
