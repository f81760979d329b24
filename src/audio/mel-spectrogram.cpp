#include "think2sing/audio/mel-spectrogram.h"

#include "think2sing/audio/fftw-planner.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

}  // namespace

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

MelSpectrogram::MelSpectrogram(const MelConfig& config) : config_(config) {
  if (config_.window <= 0 || config_.fft_size < config_.window || config_.bands <= 0 ||
      config_.fmax > config_.sample_rate / 2.0 || config_.fmin < 0 || config_.fmin >= config_.fmax) {
    throw InternalError("MelSpectrogram: invalid configuration");
  }
  const int n = config_.fft_size;
  const int bins = n / 2 + 1;
  hann_.resize(config_.window);
  double energy = 0.0;
  for (int i = 0; i < config_.window; ++i) {
    hann_[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / config_.window));
    energy += hann_[i] * hann_[i];
  }
  power_scale_ = 1.0 / energy;
  power_.resize(bins);
  {
    std::lock_guard lock(fftw_planner_mutex());
    fft_in_ = fftwf_alloc_real(n);
    fft_out_ = fftwf_alloc_complex(bins);
    plan_ = fftwf_plan_dft_r2c_1d(n, fft_in_, static_cast<fftwf_complex*>(fft_out_), FFTW_ESTIMATE);
  }
  if (!plan_) throw InternalError("MelSpectrogram: FFTW plan failed");

  // Triangles between consecutive mel points, each normalised to unit area (Slaney-style).
  const double mel_lo = hz_to_mel(config_.fmin), mel_hi = hz_to_mel(config_.fmax);
  std::vector<double> edges(config_.bands + 2);
  for (int i = 0; i < config_.bands + 2; ++i) {
    edges[i] = mel_to_hz(mel_lo + (mel_hi - mel_lo) * i / (config_.bands + 1));
  }
  const double bin_hz = static_cast<double>(config_.sample_rate) / n;
  first_bin_.resize(config_.bands);
  weights_.resize(config_.bands);
  for (int b = 0; b < config_.bands; ++b) {
    const double lo = edges[b], mid = edges[b + 1], hi = edges[b + 2];
    const double norm = 2.0 / (hi - lo);
    int first = -1;
    std::vector<float> w;
    for (int k = 0; k < bins; ++k) {
      const double f = k * bin_hz;
      double v = 0.0;
      if (f > lo && f < hi) v = f <= mid ? (f - lo) / (mid - lo) : (hi - f) / (hi - mid);
      if (v > 0.0) {
        if (first < 0) first = k;
        w.resize(k - first + 1, 0.0f);
        w[k - first] = static_cast<float>(v * norm);
      }
    }
    if (first < 0) {
      // Narrower than one FFT bin (low bands with many bands): take the nearest bin.
      first = std::clamp(static_cast<int>(std::lround(mid / bin_hz)), 0, bins - 1);
      w.assign(1, static_cast<float>(1.0 / bin_hz));
    }
    first_bin_[b] = first;
    weights_[b] = std::move(w);
  }
}

MelSpectrogram::~MelSpectrogram() {
  std::lock_guard lock(fftw_planner_mutex());
  if (plan_) fftwf_destroy_plan(plan_);
  fftwf_free(fft_in_);
  fftwf_free(fft_out_);
}

double MelSpectrogram::band_centre_hz(int b) const {
  const double mel_lo = hz_to_mel(config_.fmin), mel_hi = hz_to_mel(config_.fmax);
  return mel_to_hz(mel_lo + (mel_hi - mel_lo) * (b + 1) / (config_.bands + 1));
}

void MelSpectrogram::compute(const float* window, float* out) {
  const int n = config_.fft_size;
  std::fill(fft_in_, fft_in_ + n, 0.0f);
  for (int i = 0; i < config_.window; ++i) fft_in_[i] = window[i] * hann_[i];
  fftwf_execute(plan_);
  const auto* spec = static_cast<const fftwf_complex*>(fft_out_);
  const double bin_hz = static_cast<double>(config_.sample_rate) / n;
  for (std::size_t k = 0; k < power_.size(); ++k) {
    power_[k] = static_cast<float>((spec[k][0] * spec[k][0] + spec[k][1] * spec[k][1]) * power_scale_);
  }
  for (int b = 0; b < config_.bands; ++b) {
    double sum = 0.0;
    const auto& w = weights_[b];
    for (std::size_t j = 0; j < w.size(); ++j) sum += w[j] * power_[first_bin_[b] + j];
    sum *= bin_hz;  // unit-area triangles: mean power density over the band
    out[b] = static_cast<float>(std::log(std::max(sum, 1e-10)));
  }
}

}  // namespace t2s
