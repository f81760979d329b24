#include "test-support.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace t2s::test {

std::filesystem::path scratch_path(const std::string& name) {
  // ctest runs every test in its own process, several at once: a helper that several tests call with one name
  // must still get one folder per test, so the running test's full name is part of the folder's.
  std::string owner;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
    owner = std::string("@") + info->test_suite_name() + "." + info->name();
    for (char& c : owner)
      if (c == '/') c = '_';
  }
  return std::filesystem::path(T2S_TEST_WORK) / (name + owner);
}

std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = scratch_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

RunResult run_command(const std::string& command) {
  RunResult r;
  std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command);
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  int status = ::pclose(pipe);
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  // A shell reports a child killed by a signal as 128 + signal.
  if (r.exit_code > 128 && r.exit_code < 160) r.signal = r.exit_code - 128;
  return r;
}

RunResult run_think2sing(const std::string& args) { return run_command(std::string(T2S_BINARY) + " " + args); }

std::filesystem::path shared_test_data(const std::string& name, const std::vector<std::string>& commands, std::string* error) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(T2S_TEST_WORK) / name;
  fs::create_directories(root.parent_path());
  const std::string stamp = std::to_string(fs::last_write_time(T2S_BINARY).time_since_epoch().count());
  error->clear();
  int lock = ::open((root.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  if (!fs::exists(root / "done") || read_file(root / "done") != stamp) {
    fs::remove_all(root);
    fs::create_directories(root);
    for (std::string args : commands) {
      for (std::size_t at; (at = args.find("{root}")) != std::string::npos;) args.replace(at, 6, root.string());
      auto r = run_think2sing("-q " + args);
      if (r.exit_code != 0) {
        *error = "think2sing " + args + " failed: " + r.output;
        break;
      }
    }
    if (error->empty()) write_file(root / "done", stamp);
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return root;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

}  // namespace t2s::test
