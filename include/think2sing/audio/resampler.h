#pragma once
// Streaming sample-rate conversion (libsamplerate, sinc) of a mono signal, used to bring any
// input to the analysis rate of 16 kHz.
//
// Not thread-safe per object.
#include <vector>

struct SRC_STATE_tag;

namespace t2s {

inline constexpr int kAnalysisSampleRate = 16000;  // Hz: every analysis runs at this rate

class Resampler {
 public:
  // Throws InternalError when libsamplerate cannot be set up.
  Resampler(int input_rate, int output_rate = kAnalysisSampleRate);
  ~Resampler();
  Resampler(const Resampler&) = delete;
  Resampler& operator=(const Resampler&) = delete;

  // Converts one block and appends the output samples to `out`. Call once with
  // `end_of_input = true` (the block may be empty) to flush the filter's tail.
  // When the rates are equal the samples are copied unchanged.
  void process(const std::vector<float>& in, bool end_of_input, std::vector<float>& out);

  double ratio() const { return ratio_; }

 private:
  SRC_STATE_tag* state_ = nullptr;
  double ratio_ = 1.0;
};

}  // namespace t2s
