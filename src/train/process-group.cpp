#include "process-group.h"

#include <cstdlib>
#include <cstring>
#include <map>

#ifdef USE_C10D_GLOO
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif
#if defined(USE_C10D_NCCL) && __has_include(<torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>)
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#define T2S_HAVE_NCCL 1
#endif

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

namespace t2s::train {

#ifdef USE_C10D_GLOO

struct ProcessGroup::Impl {
  torch::Device device{torch::kCPU};
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
#ifdef T2S_HAVE_NCCL
  c10::intrusive_ptr<c10d::ProcessGroupNCCL> nccl;
#endif
  // Runs a collective on whichever backend this group has and waits for it.
  template <typename F>
  void run(const char* what, F&& op) {
    try {
#ifdef T2S_HAVE_NCCL
      if (nccl) {
        op(*nccl)->wait();
        return;
      }
#endif
      op(*gloo)->wait();
    } catch (const c10::Error& e) {
      throw InternalError(std::string("distributed ") + what + " failed (did another worker stop?): " +
                          e.what_without_backtrace());
    }
  }
};

namespace {
bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1"; }
}  // namespace

ProcessGroup::ProcessGroup(const DistributedEnv& env, const torch::Device& device)
    : impl_(std::make_unique<Impl>()), rank_(env.rank), world_(env.world_size) {
  impl_->device = device;
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(env.master_port);
    so.isServer = env.rank == 0;
    so.numWorkers = static_cast<std::size_t>(env.world_size);
    so.waitWorkers = true;
    so.timeout = std::chrono::minutes(10);
    impl_->store = c10::make_intrusive<c10d::TCPStore>(env.master_addr, so);
#ifdef T2S_HAVE_NCCL
    if (device.is_cuda()) {
      impl_->nccl = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, env.rank, env.world_size);
      log_debug("rank {}/{}: NCCL process group on {}", env.rank, env.world_size, device.str());
      return;
    }
#endif
    auto opts = c10d::ProcessGroupGloo::Options::create();
    if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname && *ifname)
      opts->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
    else if (is_loopback(env.master_addr))
      opts->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    else
      opts->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    opts->threads = 2;
    impl_->gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, env.rank, env.world_size, opts);
    log_debug("rank {}/{}: Gloo process group via {}:{}", env.rank, env.world_size, env.master_addr, env.master_port);
  } catch (const c10::Error& e) {
    throw InternalError("cannot join the process group at " + env.master_addr + ":" + std::to_string(env.master_port) +
                        " as rank " + std::to_string(env.rank) + " of " + std::to_string(env.world_size) + ": " +
                        e.what_without_backtrace());
  }
}

ProcessGroup::~ProcessGroup() = default;

void ProcessGroup::allreduce_mean(const std::vector<torch::Tensor>& tensors) {
  if (tensors.empty()) return;
  torch::NoGradGuard g;
  std::vector<torch::Tensor> flat_parts;
  flat_parts.reserve(tensors.size());
  for (const auto& t : tensors) flat_parts.push_back(t.reshape({-1}));
  std::vector<torch::Tensor> buffer = {torch::cat(flat_parts).to(impl_->device)};
  impl_->run("allreduce", [&](auto& pg) { return pg.allreduce(buffer, c10d::AllreduceOptions{}); });
  buffer[0].div_(world_);
  int64_t at = 0;
  for (const auto& t : tensors) {
    const int64_t n = t.numel();
    t.copy_(buffer[0].narrow(0, at, n).view(t.sizes()));
    at += n;
  }
}

void ProcessGroup::allreduce_gradients(const std::vector<torch::Tensor>& parameters) {
  if (parameters.empty()) return;
  torch::NoGradGuard g;
  const int64_t P = static_cast<int64_t>(parameters.size());
  std::vector<torch::Tensor> parts;
  parts.reserve(parameters.size() + 1);
  auto defined = torch::zeros({P});
  for (int64_t i = 0; i < P; ++i) {
    const auto& p = parameters[i];
    if (p.grad().defined()) {
      parts.push_back(p.grad().reshape({-1}).to(torch::kFloat32));
      defined[i] = 1.0f;
    } else {
      parts.push_back(torch::zeros({p.numel()}, p.options().dtype(torch::kFloat32)));
    }
  }
  parts.push_back(defined.to(parameters.front().device()));
  std::vector<torch::Tensor> buffer = {torch::cat(parts).to(impl_->device)};
  impl_->run("gradient allreduce", [&](auto& pg) { return pg.allreduce(buffer, c10d::AllreduceOptions{}); });
  auto flat = buffer[0];
  auto flags = flat.narrow(0, flat.numel() - P, P).cpu();
  const float* f = flags.data_ptr<float>();
  int64_t at = 0;
  for (int64_t i = 0; i < P; ++i) {
    auto p = parameters[i];
    const int64_t n = p.numel();
    if (f[i] > 0.0f) {
      auto mean = flat.narrow(0, at, n).view(p.sizes()).div(world_).to(p.device(), p.scalar_type());
      if (p.grad().defined())
        p.mutable_grad().copy_(mean);
      else
        p.mutable_grad() = mean.clone();
    }
    at += n;
  }
}

void ProcessGroup::broadcast(const std::vector<torch::Tensor>& tensors, int root) {
  // one flattened buffer per dtype
  std::map<int, std::vector<torch::Tensor>> by_type;
  for (const auto& t : tensors) by_type[static_cast<int>(t.scalar_type())].push_back(t);
  for (auto& [type, group] : by_type) {
    std::vector<torch::Tensor> parts;
    for (const auto& t : group) parts.push_back(t.reshape({-1}));
    std::vector<torch::Tensor> buffer = {torch::cat(parts).to(impl_->device)};
    c10d::BroadcastOptions o;
    o.rootRank = root;
    impl_->run("broadcast", [&](auto& pg) { return pg.broadcast(buffer, o); });
    int64_t at = 0;
    torch::NoGradGuard g;
    for (const auto& t : group) {
      const int64_t n = t.numel();
      t.copy_(buffer[0].narrow(0, at, n).view(t.sizes()));
      at += n;
    }
  }
}

void ProcessGroup::broadcast_bytes(std::string& bytes, int root) {
  auto on_device = torch::TensorOptions().device(impl_->device);
  std::vector<torch::Tensor> size = {torch::full({1}, static_cast<int64_t>(bytes.size()), on_device.dtype(torch::kLong))};
  c10d::BroadcastOptions o;
  o.rootRank = root;
  impl_->run("broadcast", [&](auto& pg) { return pg.broadcast(size, o); });
  const int64_t n = size[0].item<int64_t>();
  torch::Tensor data = torch::empty({n}, torch::kUInt8);
  if (rank_ == root) std::memcpy(data.data_ptr<uint8_t>(), bytes.data(), static_cast<std::size_t>(n));
  std::vector<torch::Tensor> buffer = {data.to(impl_->device)};
  if (n > 0) impl_->run("broadcast", [&](auto& pg) { return pg.broadcast(buffer, o); });
  data = buffer[0].cpu();
  bytes.assign(reinterpret_cast<const char*>(data.data_ptr<uint8_t>()), static_cast<std::size_t>(n));
}

void ProcessGroup::barrier() {
  impl_->run("barrier", [&](auto& pg) { return pg.barrier(c10d::BarrierOptions{}); });
}

#else  // no c10d in this libtorch

struct ProcessGroup::Impl {};

ProcessGroup::ProcessGroup(const DistributedEnv& env, const torch::Device&) {
  throw UserError("WORLD_SIZE=" + std::to_string(env.world_size) +
                  ": this libtorch was built without c10d Gloo, so distributed training is not available");
}
ProcessGroup::~ProcessGroup() = default;
void ProcessGroup::allreduce_mean(const std::vector<torch::Tensor>&) {}
void ProcessGroup::allreduce_gradients(const std::vector<torch::Tensor>&) {}
void ProcessGroup::broadcast(const std::vector<torch::Tensor>&, int) {}
void ProcessGroup::broadcast_bytes(std::string&, int) {}
void ProcessGroup::barrier() {}

#endif

}  // namespace t2s::train
