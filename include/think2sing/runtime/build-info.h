#pragma once
// The compute runtime (libtorch on CPU, or CUDA when the linked libtorch has it).
#include <string>

namespace t2s {

// Human-readable description of the compute backend: libtorch version, BLAS, threads, CUDA.
std::string build_info();

// Sets the number of intra-op threads (0 = leave libtorch's default: all cores).
// libtorch's intra-op parallelism is OpenMP's, whose thread count belongs to the calling thread: a
// worker thread can lower its own share without touching the others'.
void set_compute_threads(int threads);

// The calling thread's number of intra-op threads.
int compute_threads();

}  // namespace t2s
