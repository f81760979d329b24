#include "think2sing/train/distributed.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

extern char** environ;

namespace t2s {

namespace {

int parse_int(const char* name, const std::string& value, int lo, int hi) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || v < lo || v > hi)
    throw UserError(std::string(name) + "='" + value + "': expected an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "] (torchrun's environment)");
  return static_cast<int>(v);
}

}  // namespace

DistributedEnv parse_distributed_env(const std::function<const char*(const char*)>& getenv) {
  auto get = [&](const char* name) -> const char* { return getenv(name); };
  DistributedEnv env;
  const char* world = get("WORLD_SIZE");
  if (world) env.world_size = parse_int("WORLD_SIZE", world, 1, 65536);
  if (env.world_size == 1) {
    // one process: RANK/LOCAL_RANK may be set (torchrun --nproc-per-node 1) but must be 0
    for (const char* name : {"RANK", "LOCAL_RANK"})
      if (const char* v = get(name)) {
        if (parse_int(name, v, 0, 65535) != 0)
          throw UserError(std::string(name) + "=" + v + " but WORLD_SIZE is " + (world ? "1" : "not set") +
                          " (torchrun's environment)");
      }
    return env;
  }
  auto required = [&](const char* name) -> std::string {
    const char* v = get(name);
    if (!v || !*v) throw UserError(std::string(name) + " is not set but WORLD_SIZE=" + world + " (torchrun's environment)");
    return v;
  };
  env.rank = parse_int("RANK", required("RANK"), 0, env.world_size - 1);
  env.local_rank = parse_int("LOCAL_RANK", required("LOCAL_RANK"), 0, env.world_size - 1);
  env.master_addr = required("MASTER_ADDR");
  env.master_port = parse_int("MASTER_PORT", required("MASTER_PORT"), 1, 65535);
  return env;
}

DistributedEnv distributed_env() {
  return parse_distributed_env([](const char* name) { return std::getenv(name); });
}

int free_local_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw InternalError(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const int e = errno;
    ::close(fd);
    throw InternalError(std::string("cannot find a free TCP port: ") + std::strerror(e));
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

std::vector<std::string> worker_arguments(const std::vector<std::string>& arguments, int threads) {
  std::vector<std::string> out = {"--threads", std::to_string(threads)};
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& a = arguments[i];
    if (a == "--nproc" || a == "--threads") {
      ++i;  // and its value
      continue;
    }
    if (a.rfind("--nproc=", 0) == 0 || a.rfind("--threads=", 0) == 0) continue;
    out.push_back(a);
  }
  return out;
}

std::vector<std::string> process_arguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> out;
  std::string cur;
  for (char c : bytes) {
    if (c == '\0') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

namespace {

// The running workers, for the signal handler (async-signal-safe: only kill()).
constexpr int kMaxWorkers = 1024;
volatile pid_t g_workers[kMaxWorkers];
volatile int g_count = 0;
volatile sig_atomic_t g_signal = 0;

void forward_signal(int sig) {
  g_signal = sig;
  for (int i = 0; i < g_count; ++i)
    if (g_workers[i] > 0) ::kill(g_workers[i], sig);
}

bool is_launch_variable(const char* entry) {
  for (const char* name : {"MASTER_ADDR=", "MASTER_PORT=", "WORLD_SIZE=", "RANK=", "LOCAL_RANK="})
    if (std::strncmp(entry, name, std::strlen(name)) == 0) return true;
  return false;
}

}  // namespace

int launch_local_workers(const LocalLaunch& launch, int* failed_rank) {
  const int n = launch.workers;
  if (n < 1 || n > kMaxWorkers) throw UserError("--nproc: between 1 and " + std::to_string(kMaxWorkers) + " workers");
  const int port = launch.port > 0 ? launch.port : free_local_port();
  // argv and envp of every worker, built before fork (the child only calls async-signal-safe functions)
  std::vector<std::string> base_env;
  for (char** e = environ; e && *e; ++e)
    if (!is_launch_variable(*e)) base_env.emplace_back(*e);
  std::vector<std::vector<std::string>> envs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    envs[i] = base_env;
    envs[i].push_back("MASTER_ADDR=127.0.0.1");
    envs[i].push_back("MASTER_PORT=" + std::to_string(port));
    envs[i].push_back("WORLD_SIZE=" + std::to_string(n));
    envs[i].push_back("RANK=" + std::to_string(i));
    envs[i].push_back("LOCAL_RANK=" + std::to_string(i));
  }
  const std::string exe = launch.executable.string();
  std::vector<char*> argv = {const_cast<char*>(exe.c_str())};
  for (const std::string& a : launch.arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  struct sigaction forward {}, old_int {}, old_term {};
  forward.sa_handler = forward_signal;
  sigemptyset(&forward.sa_mask);
  g_signal = 0;
  g_count = 0;
  ::sigaction(SIGINT, &forward, &old_int);
  ::sigaction(SIGTERM, &forward, &old_term);
  const pid_t parent = ::getpid();
  std::vector<pid_t> pids(static_cast<std::size_t>(n), -1);
  std::vector<bool> done(static_cast<std::size_t>(n), false);
  int result = 0, failed = -1, remaining = 0;
  auto terminate_all = [&](int sig) {
    for (int i = 0; i < n; ++i)
      if (pids[i] > 0 && !done[i]) ::kill(pids[i], sig);
  };
  for (int i = 0; i < n; ++i) {
    std::vector<char*> envp;
    for (const std::string& e : envs[i]) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      result = 1;
      failed = i;
      log_message(LogLevel::kQuiet, "error: ", std::string("fork: ") + std::strerror(errno));
      break;
    }
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::execve(exe.c_str(), argv.data(), envp.data());
      ::_exit(127);
    }
    pids[i] = pid;
    g_workers[i] = pid;
    g_count = i + 1;
    ++remaining;
  }
  if (result != 0) terminate_all(SIGTERM);
  // Wait for all; after a failure the rest get SIGTERM, then SIGKILL 10 s later.
  using clock = std::chrono::steady_clock;
  clock::time_point kill_at = result != 0 ? clock::now() + std::chrono::seconds(10) : clock::time_point::max();
  while (remaining > 0) {
    int status = 0;
    const pid_t p = ::waitpid(-1, &status, WNOHANG);
    if (p < 0 && errno != EINTR) break;
    if (p <= 0) {
      if (clock::now() >= kill_at) {
        terminate_all(SIGKILL);
        kill_at = clock::time_point::max();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    int i = 0;
    while (i < n && pids[i] != p) ++i;
    if (i == n) continue;  // not one of ours
    done[i] = true;
    g_workers[i] = -1;
    --remaining;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
    if (code != 0 && result == 0) {
      result = code;
      failed = i;
      if (WIFSIGNALED(status))
        log_message(LogLevel::kQuiet, "error: ", fmt::format("worker {} of {} was killed by signal {}", i, n, WTERMSIG(status)));
      terminate_all(SIGTERM);
      kill_at = clock::now() + std::chrono::seconds(10);
    }
  }
  g_count = 0;
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  if (failed_rank) *failed_rank = failed;
  if (const int sig = g_signal) {
    // interrupted: die of the same signal, as a single process would
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
  return result;
}

}  // namespace t2s
