#pragma once
// The one compute device of a run (train, generate). Internal header (includes torch).
#include <torch/torch.h>

#include <string>

namespace t2s::model {

// "auto" = CUDA when this libtorch has it and a GPU is present, else the CPU; "cpu"; "cuda" or
// "cuda:N". `local_rank` picks the GPU for "auto" / "cuda" (one GPU per distributed worker, modulo
// the GPU count). UserError for an unknown spec, or "cuda" without CUDA.
torch::Device resolve_device(const std::string& spec, int local_rank = 0);

}  // namespace t2s::model
