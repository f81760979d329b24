#include "think2sing/audio/resampler.h"

#include <samplerate.h>

#include <cmath>

#include "think2sing/core/error.h"

namespace t2s {

Resampler::Resampler(int input_rate, int output_rate) {
  if (input_rate <= 0 || output_rate <= 0) throw InternalError("Resampler: non-positive sample rate");
  ratio_ = static_cast<double>(output_rate) / input_rate;
  if (input_rate == output_rate) return;
  int err = 0;
  state_ = src_new(SRC_SINC_MEDIUM_QUALITY, 1, &err);
  if (!state_) throw InternalError(std::string("libsamplerate: ") + src_strerror(err));
}

Resampler::~Resampler() {
  if (state_) src_delete(state_);
}

void Resampler::process(const std::vector<float>& in, bool end_of_input, std::vector<float>& out) {
  if (!state_) {
    out.insert(out.end(), in.begin(), in.end());
    return;
  }
  const std::size_t offset = out.size();
  // Room for this block plus the filter delay released at the end.
  const std::size_t capacity = static_cast<std::size_t>(std::ceil(in.size() * ratio_)) + 4096;
  out.resize(offset + capacity);
  SRC_DATA data{};
  data.data_in = in.data();
  data.input_frames = static_cast<long>(in.size());
  data.data_out = out.data() + offset;
  data.output_frames = static_cast<long>(capacity);
  data.src_ratio = ratio_;
  data.end_of_input = end_of_input ? 1 : 0;
  std::size_t produced = 0;
  for (;;) {
    const int err = src_process(state_, &data);
    if (err != 0) throw InternalError(std::string("libsamplerate: ") + src_strerror(err));
    produced += static_cast<std::size_t>(data.output_frames_gen);
    data.data_in += data.input_frames_used;
    data.input_frames -= data.input_frames_used;
    // Stop when all input is consumed and (at the end) the tail has been drained.
    if (data.input_frames == 0 && (!end_of_input || data.output_frames_gen == 0)) break;
    if (out.size() - offset - produced < 1024) out.resize(out.size() + 4096);
    const std::size_t room = out.size() - offset - produced;
    data.data_out = out.data() + offset + produced;
    data.output_frames = static_cast<long>(room);
  }
  out.resize(offset + produced);
}

}  // namespace t2s
