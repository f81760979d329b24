#pragma once
// Log-mel spectrogram of one analysis window: Hann window, power spectrum, triangular
// mel filters (HTK mel scale, area-normalised), natural log with a floor.
// Defaults follow the paper's audio features: 80 bands, 25 ms window, 10 ms hop at 16 kHz.
//
// Not thread-safe per object (it owns FFT buffers); construct one per thread.
#include <cstddef>
#include <vector>

typedef struct fftwf_plan_s* fftwf_plan;

namespace t2s {

struct MelConfig {
  int sample_rate = 16000;  // Hz
  int window = 400;         // samples (25 ms at 16 kHz)
  int fft_size = 512;       // samples, >= window
  int bands = 80;
  double fmin = 0.0;        // Hz
  double fmax = 8000.0;     // Hz, <= sample_rate / 2
};

inline constexpr float kLogMelFloor = -23.025851f;  // ln(1e-10): the value of a silent band

class MelSpectrogram {
 public:
  explicit MelSpectrogram(const MelConfig& config = {});
  ~MelSpectrogram();
  MelSpectrogram(const MelSpectrogram&) = delete;
  MelSpectrogram& operator=(const MelSpectrogram&) = delete;

  const MelConfig& config() const { return config_; }

  // window: config().window samples (already centred on the frame time) -> out: config().bands
  // values of ln(mel power), power of a full-scale signal normalised to the window energy.
  void compute(const float* window, float* out);

  // Centre frequency of band b in Hz.
  double band_centre_hz(int b) const;

 private:
  MelConfig config_;
  std::vector<float> hann_;
  float* fft_in_ = nullptr;
  void* fft_out_ = nullptr;  // fftwf_complex[fft_size / 2 + 1]
  fftwf_plan plan_ = nullptr;
  // Sparse filter bank: for band b, weights_[b][k - first_bin_[b]].
  std::vector<int> first_bin_;
  std::vector<std::vector<float>> weights_;
  std::vector<float> power_;
  double power_scale_ = 1.0;
};

}  // namespace t2s
