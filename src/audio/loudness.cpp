#include "think2sing/audio/loudness.h"

#include <algorithm>
#include <cmath>

namespace t2s {

double power_to_dbfs(double mean_square) {
  if (!(mean_square > 0.0)) return kSilenceDbfs;
  return std::max(kSilenceDbfs, 10.0 * std::log10(mean_square));
}

double rms_dbfs(const float* samples, std::size_t n) {
  if (n == 0) return kSilenceDbfs;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += static_cast<double>(samples[i]) * samples[i];
  return power_to_dbfs(sum / static_cast<double>(n));
}

}  // namespace t2s
