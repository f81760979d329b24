#pragma once
// The trainer's data-parallel process group on PyTorch's own engine (c10d): a TCPStore served by
// rank 0 and ProcessGroupGloo on it (ProcessGroupNCCL instead for CUDA tensors when libtorch is
// built with NCCL). Internal header (includes torch).
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "think2sing/train/distributed.h"

namespace t2s::train {

class ProcessGroup {
 public:
  // Joins the group described by `env` (world_size > 1); blocks until every rank has joined.
  // `device` is where the collective's tensors live (CPU: Gloo; CUDA: NCCL when available, else Gloo).
  // Throws UserError when this libtorch has no c10d backend, InternalError when joining fails.
  ProcessGroup(const DistributedEnv& env, const torch::Device& device);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const { return rank_; }
  int world_size() const { return world_; }

  // In place: every tensor becomes the mean over ranks (one flattened float32 buffer, one allreduce).
  // All tensors must be float32 on the group's device, with the same shapes on every rank.
  void allreduce_mean(const std::vector<torch::Tensor>& tensors);
  // The gradients of `parameters` become their mean over ranks; a parameter whose gradient is
  // undefined on some ranks counts as a zero gradient there, one undefined on every rank stays
  // undefined (so that Adam skips it as it would in one process).
  void allreduce_gradients(const std::vector<torch::Tensor>& parameters);
  // In place: every tensor takes rank `root`'s values (one flattened buffer per dtype).
  void broadcast(const std::vector<torch::Tensor>& tensors, int root = 0);
  // Rank `root`'s bytes on every rank (length first, then the bytes).
  void broadcast_bytes(std::string& bytes, int root = 0);
  void barrier();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rank_ = 0, world_ = 1;
};

}  // namespace t2s::train
