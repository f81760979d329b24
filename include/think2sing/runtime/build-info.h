#pragma once
// The compute runtime (libtorch on CPU, or CUDA when the linked libtorch has it).
#include <string>

namespace t2s {

// Human-readable description of the compute backend: libtorch version, BLAS, threads, CUDA.
std::string build_info();

// Sets the number of intra-op threads (0 = leave libtorch's default, which is not always every core:
// on the 2-core development VM libtorch starts with one).
// libtorch's intra-op parallelism is OpenMP's, whose thread count belongs to the calling thread: a
// worker thread can lower its own share without touching the others'.
void set_compute_threads(int threads);

// The calling thread's number of intra-op threads.
int compute_threads();

// Sets the calling thread's intra-op threads back to what they were at construction when it goes
// out of scope (a stage whose workers lower their share, the caller among them).
class RestoreComputeThreads {
 public:
  RestoreComputeThreads() : threads_(compute_threads()) {}
  ~RestoreComputeThreads() { set_compute_threads(threads_); }
  RestoreComputeThreads(const RestoreComputeThreads&) = delete;
  RestoreComputeThreads& operator=(const RestoreComputeThreads&) = delete;
  int threads() const { return threads_; }

 private:
  int threads_;
};

// The threads that sample windows side by side (model/window-sampler.h), each with one intra-op
// thread, which is where two cores pay (docs/MODEL.md, speed): the user's --threads, 0 = every
// core (the default until set). Process-wide.
void set_parallel_workers(int requested);
int parallel_workers();

}  // namespace t2s
