#pragma once
// The compute runtime (libtorch on CPU, or CUDA when the linked libtorch has it).
#include <string>

namespace t2s {

// Human-readable description of the compute backend: libtorch version, BLAS, threads, CUDA.
std::string build_info();

// Sets the number of intra-op threads (0 = leave libtorch's default: all cores).
void set_compute_threads(int threads);

}  // namespace t2s
