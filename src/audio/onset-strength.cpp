#include "think2sing/audio/onset-strength.h"

#include <algorithm>

namespace t2s {

float OnsetStrength::next(const float* log_mel) {
  double flux = 0.0;
  if (have_previous_) {
    for (std::size_t b = 0; b < previous_.size(); ++b) flux += std::max(0.0f, log_mel[b] - previous_[b]);
  }
  std::copy(log_mel, log_mel + previous_.size(), previous_.begin());
  have_previous_ = true;
  return previous_.empty() ? 0.0f : static_cast<float>(flux / previous_.size());
}

}  // namespace t2s
