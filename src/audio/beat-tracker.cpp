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

}  // namespace

double estimate_tempo(const std::vector<float>& onset, double hop_s, const BeatTrackerConfig& config) {
  const auto env = normalised_envelope(onset, hop_s);
  const auto min_lag = static_cast<std::size_t>(std::floor(60.0 / config.max_bpm / hop_s));
  const auto max_lag = static_cast<std::size_t>(std::ceil(60.0 / config.min_bpm / hop_s));
  if (env.size() < 2 * max_lag || std::all_of(env.begin(), env.end(), [](double v) { return v == 0.0; })) {
    // Shorter than two slow beats: use what there is.
    if (env.size() < 2 * min_lag + 2) return 0.0;
  }
  const std::size_t top = std::min(max_lag, env.size() / 2);
  std::vector<double> score(top + 2, 0.0), correlation(top + 2, 0.0);
  // Pearson autocorrelation of the envelope: ~0 at every lag for noise, high for a pulse.
  double mean = 0.0, var = 0.0;
  for (double v : env) mean += v;
  mean /= static_cast<double>(env.size());
  for (double v : env) var += (v - mean) * (v - mean);
  var /= static_cast<double>(env.size());
  if (!(var > 0.0)) return 0.0;
  double best = 0.0;
  std::size_t best_lag = 0;
  for (std::size_t lag = min_lag; lag <= top; ++lag) {
    double ac = 0.0;
    for (std::size_t i = lag; i < env.size(); ++i) ac += (env[i] - mean) * (env[i - lag] - mean);
    ac /= static_cast<double>(env.size() - lag) * var;
    correlation[lag] = ac;
    const double bpm = 60.0 / (lag * hop_s);
    const double octaves = std::log2(bpm / config.prior_bpm) / config.prior_octaves;
    score[lag] = ac * std::exp(-0.5 * octaves * octaves);
    if (score[lag] > best) {
      best = score[lag];
      best_lag = lag;
    }
  }
  if (best_lag == 0 || !(best > 0.0)) return 0.0;
  log_debug("beat periodicity {:.3f} at {:.1f} BPM", correlation[best_lag], 60.0 / (best_lag * hop_s));
  if (correlation[best_lag] < config.min_periodicity) return 0.0;  // no steady pulse
  // Parabolic refinement of the peak lag.
  double lag = static_cast<double>(best_lag);
  if (best_lag > min_lag && best_lag < top) {
    const double a = score[best_lag - 1], b = score[best_lag], c = score[best_lag + 1];
    const double denom = a - 2 * b + c;
    if (denom < 0.0) lag += 0.5 * (a - c) / denom;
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
