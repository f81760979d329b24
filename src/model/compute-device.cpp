#include "compute-device.h"

#include <torch/cuda.h>

#include "think2sing/core/error.h"

namespace t2s::model {

torch::Device resolve_device(const std::string& spec, int local_rank) {
  const bool cuda = torch::cuda::is_available();
  const int gpus = cuda ? static_cast<int>(torch::cuda::device_count()) : 0;
  auto gpu = [&](int index) {
    if (index < 0 || index >= gpus)
      throw UserError("--device " + spec + ": no such GPU (" + std::to_string(gpus) + " visible)");
    return torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(index));
  };
  if (spec == "cpu") return torch::Device(torch::kCPU);
  if (spec == "auto" || spec.empty()) return gpus > 0 ? gpu(local_rank % gpus) : torch::Device(torch::kCPU);
  if (spec == "cuda" || spec.rfind("cuda:", 0) == 0) {
    if (gpus == 0)
      throw UserError("--device " + spec + ": this libtorch has no CUDA or no GPU is visible (build against a CUDA "
                      "PyTorch's libtorch, docs/TRAINING.md)");
    if (spec == "cuda") return gpu(local_rank % gpus);
    const std::string n = spec.substr(5);
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos || n.size() > 4)
      throw UserError("--device " + spec + ": expected auto, cpu, cuda or cuda:N");
    return gpu(std::stoi(n));
  }
  throw UserError("--device " + spec + ": expected auto, cpu, cuda or cuda:N");
}

}  // namespace t2s::model
