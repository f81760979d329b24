#include "think2sing/audio/beat-tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/feature-extractor.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/core/log.h"

namespace t2s {
namespace {

// Envelope with its local mean (over ~1 s) removed and negative parts cut, scaled to unit std.
std::vector<double> normalised_envelope(const std::vector<float>& onset, double hop_s) {
  const std::size_t n = onset.size();
  std::vector<double> out(n, 0.0);
  if (n == 0) return out;
  const auto half = static_cast<std::ptrdiff_t>(std::lround(0.5 / hop_s));
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + onset[i];
  for (std::size_t i = 0; i < n; ++i) {
    const auto lo = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(i) - half));
    const auto hi = std::min(n, i + static_cast<std::size_t>(half) + 1);
    out[i] = std::max(0.0, onset[i] - (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo));
  }
  double sq = 0.0;
  for (double v : out) sq += v * v;
  const double std = std::sqrt(sq / static_cast<double>(n));
  if (!(std > 1e-6)) return std::vector<double>(n, 0.0);
  for (double& v : out) v /= std;
  return out;
}

// Beats in one repetition of a groove (a bar of 2, 3, 4, 6 or 8, or two bars).
constexpr double kBeatsPerRepeat[] = {2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0};

// Pearson autocorrelation of the envelope at lags [0, max_lag]: ~0 at every lag for noise, high
// for a pulse. Empty for a constant envelope.
std::vector<double> autocorrelation(const std::vector<double>& env, std::size_t max_lag) {
  double mean = 0.0, var = 0.0;
  for (double v : env) mean += v;
  mean /= static_cast<double>(env.size());
  for (double v : env) var += (v - mean) * (v - mean);
  var /= static_cast<double>(env.size());
  if (!(var > 0.0)) return {};
  std::vector<double> ac(max_lag + 1, 0.0);
  ac[0] = 1.0;
  for (std::size_t lag = 1; lag <= max_lag && lag < env.size(); ++lag) {
    double sum = 0.0;
    for (std::size_t i = lag; i < env.size(); ++i) sum += (env[i] - mean) * (env[i - lag] - mean);
    ac[lag] = sum / (static_cast<double>(env.size() - lag) * var);
  }
  return ac;
}

// The peak of `y` nearest `centre` within +-`width` samples, refined by a parabola through it and
// its neighbours. -1 when the window leaves y.
double refined_peak(const std::vector<double>& y, double centre, double width) {
  const auto lo = static_cast<std::ptrdiff_t>(std::floor(centre - width));
  const auto hi = static_cast<std::ptrdiff_t>(std::ceil(centre + width));
  if (lo < 1 || hi + 1 >= static_cast<std::ptrdiff_t>(y.size())) return -1.0;
  std::ptrdiff_t j = lo;
  for (std::ptrdiff_t k = lo; k <= hi; ++k)
    if (y[static_cast<std::size_t>(k)] > y[static_cast<std::size_t>(j)]) j = k;
  const double a = y[static_cast<std::size_t>(j - 1)], b = y[static_cast<std::size_t>(j)], c = y[static_cast<std::size_t>(j + 1)];
  const double denom = a - 2 * b + c;
  return static_cast<double>(j) + (denom < 0.0 ? 0.5 * (a - c) / denom : 0.0);
}

}  // namespace

// Tempo in three steps:
//  1. the beat lag: the autocorrelation peak under the log-normal tempo prior;
//  2. the metre: that lag must divide the groove's repetition (a bar) into whole beats. A syncopated
//     groove's kicks on the "and" put onsets three or five sixteenths apart, which correlate more
//     than its beats and read as 4/3 or 4/5 of the tempo (the synthetic corpus' funk songs mostly at
//     4/3; a drummer's funk groove of the Groove MIDI Dataset: 113 or 184 instead of 138 BPM,
//     depending on the drum sounds), while the bar repeats only at whole beats. (Counting the bar
//     into the lag's score instead made it prefer half tempo on straight songs.)
//  3. precision: the lag is re-read at the peaks near four and eight times it (a 0.5 % tempo error
//     slides a beat grid a quarter beat in 50 beats, and the beat DP then follows the sixteenths).
double estimate_tempo(const std::vector<float>& onset, double hop_s, const BeatTrackerConfig& config) {
  const auto env = normalised_envelope(onset, hop_s);
  const auto min_lag = static_cast<std::size_t>(std::floor(60.0 / config.max_bpm / hop_s));
  const auto max_lag = static_cast<std::size_t>(std::ceil(60.0 / config.min_bpm / hop_s));
  if (env.size() < 2 * max_lag || std::all_of(env.begin(), env.end(), [](double v) { return v == 0.0; })) {
    // Shorter than two slow beats: use what there is.
    if (env.size() < 2 * min_lag + 2) return 0.0;
  }
  const std::size_t top = std::min(max_lag, env.size() / 2);
  if (top < min_lag + 2) return 0.0;
  const auto ac = autocorrelation(env, std::min(8 * top + 8, env.size() / 2));
  if (ac.empty()) return 0.0;
  auto prior = [&](std::size_t lag) {
    const double octaves = std::log2(60.0 / (static_cast<double>(lag) * hop_s) / config.prior_bpm) / config.prior_octaves;
    return std::exp(-0.5 * octaves * octaves);
  };
  // The best lag of a score over [min_lag, top], parabola-refined; 0 when no lag scores above 0.
  auto best_lag = [&](auto&& score_of) {
    std::vector<double> score(top + 2, 0.0);
    std::size_t best = 0;
    for (std::size_t lag = min_lag; lag <= top; ++lag) {
      score[lag] = score_of(lag) * prior(lag);
      if (score[lag] > 0.0 && (best == 0 || score[lag] > score[best])) best = lag;
    }
    if (best == 0) return 0.0;
    return best > min_lag && best < top ? refined_peak(score, static_cast<double>(best), 0.0) : static_cast<double>(best);
  };
  double lag = best_lag([&](std::size_t l) { return ac[l]; });
  if (!(lag > 0.0)) return 0.0;
  const auto at = static_cast<std::size_t>(std::lround(lag));
  log_debug("beat periodicity {:.3f} at {:.1f} BPM", ac[at], 60.0 / (lag * hop_s));
  if (ac[at] < config.min_periodicity) return 0.0;  // no steady pulse
  // The groove's repetition: the first autocorrelation peak between 1.2 and 4 s within 10 % of the
  // highest there (a bar or two; the first of near-equal ones, as a click's every multiple is one).
  // A beat divides it into 2, 3, 4, 6, 8, 12 or 16; a lag that does not was a syncopation, and the
  // beat becomes the divisor with the best autocorrelation under a tighter prior (half an octave),
  // if that correlates at least half as well as the lag it replaces.
  const auto rep_lo = static_cast<std::size_t>(std::lround(1.2 / hop_s));
  const auto rep_hi = std::min(static_cast<std::size_t>(std::lround(4.0 / hop_s)), ac.size() - 2);
  if (rep_hi > rep_lo + 2) {
    double top_ac = 0.0;
    for (std::size_t l = rep_lo; l <= rep_hi; ++l) top_ac = std::max(top_ac, ac[l]);
    std::size_t rep = 0;
    for (std::size_t l = rep_lo + 1; l < rep_hi && rep == 0; ++l)
      if (ac[l] >= 0.9 * top_ac && ac[l] >= ac[l - 1] && ac[l] >= ac[l + 1]) rep = l;
    const double bar = rep > 0 ? refined_peak(ac, static_cast<double>(rep), 1.0) : -1.0;
    auto divides = [&](double beat_lag) {
      return std::any_of(std::begin(kBeatsPerRepeat), std::end(kBeatsPerRepeat),
                         [&](double k) { return std::abs(bar / beat_lag / k - 1.0) < 0.05; });
    };
    if (bar > 0.0 && top_ac > 0.0 && !divides(lag)) {
      double best = 0.0, best_score = 0.0;
      for (double k : kBeatsPerRepeat) {
        const double cand = bar / k;
        const auto c = static_cast<std::size_t>(std::lround(cand));
        if (c < min_lag || c > top || ac[c] < 0.5 * ac[at]) continue;
        const double octaves = std::log2(60.0 / (cand * hop_s) / config.prior_bpm) / 0.5;
        const double score = ac[c] * std::exp(-0.5 * octaves * octaves);
        if (score > best_score) best = cand, best_score = score;
      }
      log_debug("repetition every {:.2f} s: beat lag {:.1f} -> {:.1f} BPM", bar * hop_s, 60.0 / (lag * hop_s),
                best > 0.0 ? 60.0 / (best * hop_s) : 0.0);
      if (best > 0.0) lag = best;
    }
  }
  for (double k : {4.0, 8.0}) {
    const double peak = refined_peak(ac, k * lag, 0.6 * k);
    if (peak > 0.0) lag = peak / k;
  }
  return 60.0 / (lag * hop_s);
}

Beats track_beats(const std::vector<float>& onset, double hop_s, const BeatTrackerConfig& config) {
  Beats beats;
  const double bpm = estimate_tempo(onset, hop_s, config);
  if (bpm <= 0.0) return beats;
  const auto env = normalised_envelope(onset, hop_s);
  const double period = 60.0 / bpm / hop_s;  // in hops
  const auto n = static_cast<std::ptrdiff_t>(env.size());
  const auto lo = static_cast<std::ptrdiff_t>(std::floor(period / 2));
  const auto hi = static_cast<std::ptrdiff_t>(std::ceil(2 * period));
  // score[t]: best total onset strength of a beat sequence ending with a beat at t.
  std::vector<double> score(n, 0.0);
  std::vector<std::ptrdiff_t> back(n, -1);
  for (std::ptrdiff_t t = 0; t < n; ++t) {
    double best = 0.0;
    std::ptrdiff_t arg = -1;
    for (std::ptrdiff_t d = lo; d <= hi && t - d >= 0; ++d) {
      const double dev = std::log(d / period);
      const double s = score[t - d] - config.tightness * dev * dev;
      if (arg < 0 || s > best) {
        best = s;
        arg = t - d;
      }
    }
    score[t] = env[t] + (arg >= 0 && best > 0.0 ? best : 0.0);
    back[t] = arg >= 0 && best > 0.0 ? arg : -1;
  }
  // The last beat: the best score within the final period, among local maxima of the envelope.
  std::ptrdiff_t last = -1;
  for (std::ptrdiff_t t = std::max<std::ptrdiff_t>(0, n - static_cast<std::ptrdiff_t>(std::ceil(period))); t < n; ++t) {
    if (last < 0 || score[t] > score[last]) last = t;
  }
  std::vector<std::ptrdiff_t> path;
  for (std::ptrdiff_t t = last; t >= 0; t = back[t]) path.push_back(t);
  std::reverse(path.begin(), path.end());
  // Drop beats on silent stretches at the ends (no onset near them).
  auto weak = [&](std::ptrdiff_t t) {
    double m = 0.0;
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, t - 3); k <= std::min(n - 1, t + 3); ++k) m = std::max(m, env[k]);
    return m < 0.1;
  };
  while (!path.empty() && weak(path.front())) path.erase(path.begin());
  while (!path.empty() && weak(path.back())) path.pop_back();
  for (auto t : path) beats.times.push_back(static_cast<double>(t) * hop_s);
  beats.tempo_bpm = tempo_from_beats(beats.times);
  return beats;
}

double tempo_from_beats(const std::vector<double>& times) {
  if (times.size() < 4) return 0.0;
  std::vector<double> ibi;
  for (std::size_t i = 1; i < times.size(); ++i) ibi.push_back(times[i] - times[i - 1]);
  std::vector<double> sorted = ibi;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  double sum = 0.0;
  int count = 0;
  for (double d : ibi) {
    if (std::abs(d - median) <= 0.15 * median) {
      sum += d;
      ++count;
    }
  }
  return count > 0 && sum > 0.0 ? 60.0 * count / sum : 0.0;
}

Beats track_beats_file(const std::filesystem::path& path, const Progress& progress) {
  AudioDecoder decoder(path);
  FeatureExtractor features(kDefaultMotionFps, PitchConfig{}, /*with_pitch=*/false);
  extract_features(decoder, features, progress, "beats");
  std::vector<float> onset;
  onset.reserve(features.hops().size());
  for (const auto& h : features.hops()) onset.push_back(h.onset_strength);
  return track_beats(onset, kHopSeconds);
}

double beat_f_measure(const std::vector<double>& estimated, const std::vector<double>& reference,
                      double tolerance) {
  if (estimated.empty() && reference.empty()) return 1.0;
  if (estimated.empty() || reference.empty()) return 0.0;
  std::vector<bool> used(reference.size(), false);
  int hits = 0;
  for (double e : estimated) {
    int best = -1;
    double best_d = tolerance;
    for (std::size_t r = 0; r < reference.size(); ++r) {
      const double d = std::abs(e - reference[r]);
      if (!used[r] && d <= best_d) {
        best_d = d;
        best = static_cast<int>(r);
      }
    }
    if (best >= 0) {
      used[best] = true;
      ++hits;
    }
  }
  const double p = static_cast<double>(hits) / estimated.size();
  const double r = static_cast<double>(hits) / reference.size();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}

}  // namespace t2s
