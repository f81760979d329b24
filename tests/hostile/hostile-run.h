#pragma once
// Running the real binary on hostile inputs: stdout and stderr apart, a hard time limit (a hang is
// killed and reported, not waited for), the peak resident memory of the run, and the checks every
// case shares (no signal, one `error:` line, no partial or temporary file left in the output dir).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "test-support.h"

extern char** environ;

namespace t2s::test {

struct HostileRun {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  bool timed_out = false;  // killed by the time limit
  long max_rss_kb = 0;     // peak resident set size of the process
  double seconds = 0.0;
  std::string out, err;
};

// Runs `think2sing ARGS...` (no shell: arguments are passed as they are) with `env` added to the
// environment, killing it with SIGKILL after `limit_s` seconds.
inline HostileRun run_hostile(const std::vector<std::string>& args, const std::filesystem::path& log_dir,
                              double limit_s = 120.0, const std::vector<std::pair<std::string, std::string>>& env = {}) {
  namespace fs = std::filesystem;
  fs::create_directories(log_dir);
  const fs::path out_log = log_dir / "stdout.txt", err_log = log_dir / "stderr.txt";
  std::vector<std::string> argv_s = {T2S_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment is built before fork: the test process may have threads (a scripted server).
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    bool replaced = false;
    for (const auto& [k, v] : env) replaced = replaced || kv.rfind(k + "=", 0) == 0;
    if (!replaced) env_s.push_back(kv);
  }
  for (const auto& [k, v] : env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& kv : env_s) envp.push_back(kv.data());
  envp.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  HostileRun r;
  int status = 0;
  struct rusage usage {};
  for (;;) {
    const pid_t got = ::wait4(pid, &status, WNOHANG, &usage);
    if (got == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > limit_s) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = read_file(out_log);
  r.err = read_file(err_log);
  return r;
}

// Splits on single spaces (case templates hold no paths with spaces).
inline std::vector<std::string> split_args(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string a; in >> a;) out.push_back(a);
  return out;
}

// Lines of `text` that begin with "error:".
inline std::vector<std::string> error_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("error:", 0) == 0) out.push_back(line);
  return out;
}

// Every regular file under `dir` (hidden ones included), relative to it, sorted.
inline std::vector<std::string> files_under(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(std::filesystem::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// AtomicFile's temporary names: `.NAME.tmp-PID-N` (core/atomic-file.h).
inline bool is_temp_name(const std::string& relative) {
  const std::string name = std::filesystem::path(relative).filename().string();
  return !name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos;
}

}  // namespace t2s::test
