#pragma once
// Distributed data-parallel training: torchrun's environment contract and the local launcher of
// `think2sing train --nproc N`. Torch-free; the process group itself (c10d Gloo / NCCL) is internal
// to the trainer (src/train/process-group.h).
//
// Environment (set by torchrun, or by launch_local_workers):
//   WORLD_SIZE   number of workers; unset or 1 = one process, exactly the non-distributed trainer
//   RANK         this worker, 0..WORLD_SIZE-1 (rank 0 hosts the TCP store and writes the outputs)
//   LOCAL_RANK   this worker on its machine (selects the GPU cuda:LOCAL_RANK)
//   MASTER_ADDR  host of rank 0's TCP store;  MASTER_PORT  its port (1..65535)
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace t2s {

struct DistributedEnv {
  int world_size = 1;
  int rank = 0;
  int local_rank = 0;
  std::string master_addr;
  int master_port = 0;
  bool distributed() const { return world_size > 1; }
};

// Reads the variables through `getenv` (nullptr = unset). WORLD_SIZE unset or 1 gives the
// single-process environment; then RANK and LOCAL_RANK, when set, must be 0. With WORLD_SIZE > 1
// every variable is required. A malformed or missing value throws UserError naming the variable.
DistributedEnv parse_distributed_env(const std::function<const char*(const char*)>& getenv);
// The same on the process environment.
DistributedEnv distributed_env();

// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released).
int free_local_port();

struct LocalLaunch {
  std::filesystem::path executable;  // run by every worker
  std::vector<std::string> arguments;  // argv[1..] of every worker
  int workers = 2;
  int port = 0;  // MASTER_PORT; 0 = free_local_port()
};

// Starts `workers` processes with MASTER_ADDR=127.0.0.1, MASTER_PORT, WORLD_SIZE, RANK=LOCAL_RANK=i
// added to this process's environment, forwards SIGINT/SIGTERM to them and waits for all. When one
// fails (non-zero exit or a signal) the others are terminated (SIGTERM, SIGKILL after 10 s).
// Returns 0, the first failing worker's exit status, or 128 + signal for a worker killed by a
// signal; *failed_rank (if given) is set to that worker's rank (-1 when all succeeded). Workers die
// with this process (PR_SET_PDEATHSIG).
int launch_local_workers(const LocalLaunch& launch, int* failed_rank = nullptr);

// argv[1..] of this process for its workers: `--nproc N` / `--nproc=N` and any `--threads T` removed,
// `--threads threads` put first (a root option). Exposed for tests.
std::vector<std::string> worker_arguments(const std::vector<std::string>& arguments, int threads);

// argv of this process (from /proc/self/cmdline), argv[0] included.
std::vector<std::string> process_arguments();

}  // namespace t2s
