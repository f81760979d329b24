#pragma once
// RMS loudness in dBFS: 20 log10(rms), where a full-scale square wave is 0 dBFS
// (a full-scale sine is -3.01 dBFS). Silence is clamped to kSilenceDbfs.
#include <cstddef>

namespace t2s {

inline constexpr double kSilenceDbfs = -120.0;

// RMS of n samples in dBFS (kSilenceDbfs for n == 0 or digital silence). Thread-safe.
double rms_dbfs(const float* samples, std::size_t n);

// Converts a mean power (mean of squares) to dBFS, with the same floor.
double power_to_dbfs(double mean_square);

}  // namespace t2s
