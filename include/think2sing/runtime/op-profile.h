#pragma once
// Where a computation's time goes, op by op: libtorch's profiler around a function, each op's self
// time (its own, without the ops it calls), call count and, for the matrix products, the
// floating-point work done, so that a model's speed can be set against the machine's sgemm rate.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace t2s {

struct OpTime {
  std::string name;        // e.g. "aten::addmm"
  double self_ms = 0.0;    // summed over calls, on the calling thread
  std::int64_t calls = 0;
  double gflop = 0.0;      // matrix products only (mm, addmm, bmm, baddbmm): 2 M N K per call
};

struct OpProfile {
  std::vector<OpTime> ops;   // by self time, largest first
  double wall_ms = 0.0;      // of the whole function
  double self_ms = 0.0;      // every op's self time
  double gemm_ms = 0.0;      // the matrix products' self time
  double gemm_gflop = 0.0;   // their work
};

// Runs `fn` under libtorch's CPU profiler (input shapes recorded) and tabulates its ops.
OpProfile profile_ops(const std::function<void()>& fn);

}  // namespace t2s
