#include "think2sing/audio/vocal-separation.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>
#include <numbers>

#include "think2sing/audio/fftw-planner.h"
#include "think2sing/core/error.h"

namespace t2s {
namespace {

constexpr int kBins = VocalSeparator::kFft / 2 + 1;
constexpr double kBinHz = static_cast<double>(VocalSeparator::kSampleRate) / VocalSeparator::kFft;
constexpr std::int64_t kChunk = 500 * VocalSeparator::kHop;   // 8 s of output per chunk
constexpr std::int64_t kContext = 64 * VocalSeparator::kHop;  // 1.02 s each side (filters reach < 0.5 s)
// Harmonic-percussive medians (frames across time, bins across frequency).
constexpr int kDrumTimeFrames = 9, kDrumFreqBins = 17;
constexpr int kSteadyTimeFrames = 41, kSteadyFreqBins = 3;
constexpr double kSteadyWeight = 0.1;  // weight of steady partials in the f0 salience
// Predominant f0.
constexpr double kMinF0 = 70.0, kMaxF0 = 1000.0, kCandidatesPerOctave = 60.0;  // 20 cents
constexpr double kSalienceLowHz = 250.0, kSalienceHighHz = 4000.0, kHarmonicDecay = 0.9;
constexpr int kWhitenBins = 31, kF0MedianFrames = 5;
constexpr double kLogFloor = 1e-3;
constexpr double kCombWidening = 0.01;  // comb sigma: 1 bin + 1 % of the harmonic's frequency
// Gate.
constexpr int kGateSmoothFrames = 9;

float soft_mask(float keep, float other) {
  const float k = keep * keep, o = other * other;
  return k / (k + o + 1e-20f);
}

// Median of `x` over a centred window of `width` (odd), edges repeating the end values. The window
// is kept sorted as it slides (one value out, one in: a binary search and a short move each), which
// gives the same medians as sorting every window, several times faster.
void median_filter(const float* x, std::size_t n, std::size_t stride, int width, float* out, std::size_t out_stride,
                   std::vector<float>& scratch) {
  if (n == 0) return;
  const int half = width / 2;
  const auto last = static_cast<std::ptrdiff_t>(n) - 1;
  auto at = [&](std::ptrdiff_t i) { return x[std::clamp<std::ptrdiff_t>(i, 0, last) * stride]; };
  scratch.resize(width);
  for (int k = -half; k <= half; ++k) scratch[k + half] = at(k);
  std::sort(scratch.begin(), scratch.end());
  for (std::ptrdiff_t i = 0;; ++i) {
    out[i * out_stride] = scratch[half];
    if (i == last) break;
    // slide: at(i - half) leaves, at(i + half + 1) enters
    const float leaving = at(i - half), entering = at(i + half + 1);
    auto gone = std::lower_bound(scratch.begin(), scratch.end(), leaving);
    auto place = std::lower_bound(scratch.begin(), scratch.end(), entering);
    if (place > gone) {
      std::move(gone + 1, place, gone);  // close the gap, then the new value goes just before `place`
      *(place - 1) = entering;
    } else {
      std::move_backward(place, gone, gone + 1);
      *place = entering;
    }
  }
}

}  // namespace

struct VocalSeparator::Impl {
  float* frame = nullptr;              // kFft real samples
  fftwf_complex* spectrum = nullptr;   // kBins
  fftwf_plan forward = nullptr, inverse = nullptr;
  std::vector<float> window;           // periodic Hann
  float ola_norm = 1.0f;               // sum over the overlapping frames of window^2
  // Input from absolute sample buffer_start (mid, side).
  std::vector<float> mid, side;
  std::int64_t buffer_start = 0;
  std::int64_t received = 0;
  std::int64_t emitted = 0;  // output samples so far (= start of the next chunk)
  bool stereo = false;
  std::int64_t kept_frames = 0;  // frames with gate > 0.5 (for the mean f0)
  // Candidate f0s and their harmonic bins.
  std::vector<double> candidates;

  Impl() {
    window.resize(kFft);
    for (int i = 0; i < kFft; ++i) window[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / kFft));
    // Every sample sees kFft / kHop frames; the sum of their window^2 is the same at every offset.
    double norm = 0.0;
    for (int j = 0; j < kFft / kHop; ++j) norm += static_cast<double>(window[j * kHop + kHop / 2]) * window[j * kHop + kHop / 2];
    ola_norm = static_cast<float>(norm);
    std::lock_guard lock(fftw_planner_mutex());
    frame = fftwf_alloc_real(kFft);
    spectrum = fftwf_alloc_complex(kBins);
    forward = fftwf_plan_dft_r2c_1d(kFft, frame, spectrum, FFTW_ESTIMATE);
    inverse = fftwf_plan_dft_c2r_1d(kFft, spectrum, frame, FFTW_ESTIMATE);
    if (!forward || !inverse) throw InternalError("VocalSeparator: FFTW plan failed");
    for (double f = kMinF0; f <= kMaxF0; f *= std::exp2(1.0 / kCandidatesPerOctave)) candidates.push_back(f);
  }
  ~Impl() {
    std::lock_guard lock(fftw_planner_mutex());
    if (forward) fftwf_destroy_plan(forward);
    if (inverse) fftwf_destroy_plan(inverse);
    fftwf_free(frame);
    fftwf_free(spectrum);
  }

  float sample(const std::vector<float>& v, std::int64_t i) const {
    const std::int64_t k = i - buffer_start;
    return (i >= 0 && i < received && k >= 0 && k < static_cast<std::int64_t>(v.size())) ? v[k] : 0.0f;
  }

  // Computes output samples [s0, s1) into `out`, from frames centred at multiples of kHop.
  void run_chunk(std::int64_t s0, std::int64_t s1, std::vector<float>& out, VocalSeparationStats& stats);
};

void VocalSeparator::Impl::run_chunk(std::int64_t s0, std::int64_t s1, std::vector<float>& out,
                                     VocalSeparationStats& stats) {
  // Frames j with centre j * kHop in [s0 - kContext, s1 + kContext].
  const std::int64_t j0 = (s0 - kContext) / kHop;  // s0 and kContext are multiples of kHop
  const std::int64_t j1 = (s1 + kContext + kHop - 1) / kHop;
  const auto frames = static_cast<std::size_t>(j1 - j0 + 1);
  const std::size_t cells = frames * kBins;
  std::vector<std::complex<float>> X(cells);
  std::vector<float> mag(cells), pan(cells, 1.0f);
  for (std::size_t f = 0; f < frames; ++f) {
    const std::int64_t first = (j0 + static_cast<std::int64_t>(f)) * kHop - kFft / 2;
    for (int pass = 0; pass < (stereo ? 2 : 1); ++pass) {
      const auto& src = pass == 0 ? mid : side;
      for (int i = 0; i < kFft; ++i) frame[i] = sample(src, first + i) * window[i];
      fftwf_execute(forward);
      for (int k = 0; k < kBins; ++k) {
        const std::complex<float> c(spectrum[k][0], spectrum[k][1]);
        const std::size_t at = f * kBins + k;
        if (pass == 0) {
          X[at] = c;
          mag[at] = std::abs(c);
        } else {
          // Centre-ness 2|L||R| / (|L|^2 + |R|^2) = (|M|^2 - |S|^2) / (|M|^2 + |S|^2).
          const float m2 = mag[at] * mag[at], s2 = std::norm(c);
          pan[at] = std::clamp((m2 - s2) / (m2 + s2 + 1e-20f), 0.0f, 1.0f);
        }
      }
    }
  }
  if (stereo) {
    for (std::size_t i = 0; i < cells; ++i) mag[i] *= pan[i];
  }

  std::vector<float> scratch, across_time(cells), across_freq(cells), harmonic(cells), drum_keep(cells);
  // 1. drums: harmonic (median across time) vs percussive (median across frequency).
  for (int k = 0; k < kBins; ++k)
    median_filter(mag.data() + k, frames, kBins, kDrumTimeFrames, across_time.data() + k, kBins, scratch);
  for (std::size_t f = 0; f < frames; ++f)
    median_filter(mag.data() + f * kBins, kBins, 1, kDrumFreqBins, across_freq.data() + f * kBins, 1, scratch);
  for (std::size_t i = 0; i < cells; ++i) {
    drum_keep[i] = soft_mask(across_time[i], across_freq[i]);
    harmonic[i] = mag[i] * drum_keep[i];
  }
  // 2. steady partials (long median across time) vs moving ones.
  for (int k = 0; k < kBins; ++k)
    median_filter(harmonic.data() + k, frames, kBins, kSteadyTimeFrames, across_time.data() + k, kBins, scratch);
  for (std::size_t f = 0; f < frames; ++f)
    median_filter(harmonic.data() + f * kBins, kBins, 1, kSteadyFreqBins, across_freq.data() + f * kBins, 1, scratch);
  std::vector<float>& steady = across_time;  // reused: steady share of each bin
  for (std::size_t i = 0; i < cells; ++i) steady[i] = soft_mask(across_time[i], across_freq[i]);

  // 3. predominant f0 per frame on the whitened log spectrum, steady partials weighed down.
  const int top_bin = static_cast<int>(std::ceil(kSalienceHighHz / kBinHz)) + 2;
  std::vector<double> f0(frames, kMinF0);
  std::vector<float> logspec(top_bin), white(top_bin);
  for (std::size_t f = 0; f < frames; ++f) {
    for (int k = 0; k < top_bin; ++k) {
      const std::size_t at = f * kBins + k;
      logspec[k] = std::log(harmonic[at] * ((1.0f - steady[at]) + static_cast<float>(kSteadyWeight) * steady[at]) +
                            static_cast<float>(kLogFloor));
    }
    median_filter(logspec.data(), top_bin, 1, kWhitenBins, white.data(), 1, scratch);
    for (int k = 0; k < top_bin; ++k) white[k] = std::max(0.0f, logspec[k] - white[k]);
    double best = -1.0;
    for (double c : candidates) {
      double s = 0.0, weight = 1.0;
      for (int h = 1; c * h <= kSalienceHighHz; ++h, weight *= kHarmonicDecay) {
        if (c * h < kSalienceLowHz) continue;
        const int k = static_cast<int>(std::lround(c * h / kBinHz));
        s += weight * std::max({white[k - 1], white[k], white[k + 1]});
      }
      if (s > best) {
        best = s;
        f0[f] = c;
      }
    }
  }
  {
    std::vector<float> logf0(frames), smooth(frames);
    for (std::size_t f = 0; f < frames; ++f) logf0[f] = static_cast<float>(std::log(f0[f]));
    median_filter(logf0.data(), frames, 1, kF0MedianFrames, smooth.data(), 1, scratch);
    for (std::size_t f = 0; f < frames; ++f) f0[f] = std::exp(static_cast<double>(smooth[f]));
  }

  // 4-5. harmonic comb at f0, the gate, and the final mask.
  std::vector<float> comb(cells), gate(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    double e_harmonic = 1e-20, e_comb = 1e-20, e_moving = 0.0;
    for (int k = 0; k < kBins; ++k) {
      const double h = k * kBinHz / f0[f];
      const double n = std::round(h);
      const double d = (h - n) * f0[f] / kBinHz;  // distance to the nearest harmonic, bins
      // Wider for high harmonics: vibrato moves harmonic n by n times as many Hz within a window.
      const double sigma = 1.0 + kCombWidening * n * f0[f] / kBinHz;
      const std::size_t at = f * kBins + k;
      comb[at] = n >= 1.0 ? static_cast<float>(std::exp(-0.5 * d * d / (sigma * sigma))) : 0.0f;
      const double e = static_cast<double>(harmonic[at]) * harmonic[at];
      const double ec = e * comb[at] * comb[at];
      e_harmonic += e;
      e_comb += ec;
      e_moving += ec * (1.0 - steady[at]);
    }
    const double explained = e_comb / e_harmonic, moving = e_moving / e_comb;
    auto ramp = [](double x, double lo, double width) { return std::clamp((x - lo) / width, 0.0, 1.0); };
    gate[f] = static_cast<float>(ramp(explained, 0.1, 0.2) * std::max(ramp(moving, 0.5, 0.3), ramp(explained, 0.45, 0.2)));
  }
  std::vector<float> smooth_gate(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    double s = 0.0;
    for (int k = -kGateSmoothFrames / 2; k <= kGateSmoothFrames / 2; ++k)
      s += gate[std::clamp<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(f) + k, 0, static_cast<std::ptrdiff_t>(frames) - 1)];
    smooth_gate[f] = static_cast<float>(s / kGateSmoothFrames);
  }

  // Inverse STFT, overlap-add; only output samples [s0, s1) are kept.
  const std::size_t base = out.size();
  out.resize(base + static_cast<std::size_t>(s1 - s0), 0.0f);
  for (std::size_t f = 0; f < frames; ++f) {
    const std::int64_t first = (j0 + static_cast<std::int64_t>(f)) * kHop - kFft / 2;
    if (first >= s1 || first + kFft <= s0) continue;
    for (int k = 0; k < kBins; ++k) {
      const std::size_t at = f * kBins + k;
      const float m = pan[at] * drum_keep[at] * comb[at] * smooth_gate[f];
      spectrum[k][0] = X[at].real() * m;
      spectrum[k][1] = X[at].imag() * m;
    }
    fftwf_execute(inverse);
    const float scale = 1.0f / (static_cast<float>(kFft) * ola_norm);
    for (int i = 0; i < kFft; ++i) {
      const std::int64_t t = first + i;
      if (t >= s0 && t < s1) out[base + static_cast<std::size_t>(t - s0)] += frame[i] * window[i] * scale;
    }
    // Statistics over the frames whose centre lies in this chunk's output.
    const std::int64_t centre = first + kFft / 2;
    if (centre >= s0 && centre < s1) {
      ++stats.frames;
      stats.mean_gate += smooth_gate[f];
      if (smooth_gate[f] > 0.5f) {
        stats.mean_f0_hz += f0[f];
        ++kept_frames;
      }
    }
  }
}

VocalSeparator::VocalSeparator() : impl_(std::make_unique<Impl>()) {}
VocalSeparator::~VocalSeparator() = default;

void VocalSeparator::process(const float* mid, const float* side, std::size_t n, std::vector<float>& out) {
  Impl& s = *impl_;
  if (side) s.stereo = stats_.stereo = true;
  s.mid.insert(s.mid.end(), mid, mid + n);
  if (side) {
    s.side.resize(s.mid.size() - n, 0.0f);
    s.side.insert(s.side.end(), side, side + n);
  } else if (s.stereo) {
    s.side.resize(s.mid.size(), 0.0f);
  }
  s.received += static_cast<std::int64_t>(n);
  while (s.received >= s.emitted + kChunk + kContext + kFft / 2) {
    s.run_chunk(s.emitted, s.emitted + kChunk, out, stats_);
    s.emitted += kChunk;
    // Keep what the next chunk's first frame needs.
    const std::int64_t keep_from = s.emitted - kContext - kFft / 2;
    if (keep_from > s.buffer_start) {
      const auto drop = static_cast<std::size_t>(keep_from - s.buffer_start);
      s.mid.erase(s.mid.begin(), s.mid.begin() + static_cast<std::ptrdiff_t>(drop));
      if (!s.side.empty()) s.side.erase(s.side.begin(), s.side.begin() + static_cast<std::ptrdiff_t>(std::min(drop, s.side.size())));
      s.buffer_start = keep_from;
    }
  }
}

void VocalSeparator::finish(std::vector<float>& out) {
  Impl& s = *impl_;
  while (s.emitted < s.received) {
    const std::int64_t end = std::min(s.received, s.emitted + kChunk);
    s.run_chunk(s.emitted, end, out, stats_);
    s.emitted = end;
  }
  // The statistics hold sums until here.
  if (stats_.frames > 0) stats_.mean_gate /= static_cast<double>(stats_.frames);
  if (s.kept_frames > 0) stats_.mean_f0_hz /= static_cast<double>(s.kept_frames);
}

std::vector<float> separate_vocals(const std::vector<float>& mid, const std::vector<float>& side) {
  VocalSeparator separator;
  std::vector<float> out;
  out.reserve(mid.size());
  separator.process(mid.data(), side.empty() ? nullptr : side.data(), mid.size(), out);
  separator.finish(out);
  return out;
}

}  // namespace t2s
