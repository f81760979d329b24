#include "think2sing/runtime/build-info.h"

#include <ATen/Parallel.h>
#include <ATen/Version.h>
#include <ATen/Context.h>
#include <torch/version.h>

#include <algorithm>
#include <atomic>
#include <sstream>
#include <thread>

namespace t2s {

std::string build_info() {
  std::ostringstream out;
  out << "libtorch " << TORCH_VERSION << ", CUDA " << (at::hasCUDA() ? "available" : "not available") << "\n";
  out << "intra-op threads: " << at::get_num_threads() << "\n";
  // at::show_config() lists the BLAS/LAPACK the library was built against.
  std::istringstream config(at::show_config());
  for (std::string line; std::getline(config, line);) {
    if (line.find("BLAS") != std::string::npos || line.find("LAPACK") != std::string::npos) out << line << "\n";
  }
  return out.str();
}

void set_compute_threads(int threads) {
  if (threads > 0) at::set_num_threads(threads);
}

int compute_threads() { return at::get_num_threads(); }

namespace {
std::atomic<int> requested_workers{0};
}  // namespace

void set_parallel_workers(int requested) { requested_workers = std::max(0, requested); }

int parallel_workers() {
  const int r = requested_workers.load();
  return r > 0 ? r : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace t2s
