#pragma once
// Helpers shared by the tests: scratch directories and running the real binary.
#include <filesystem>
#include <string>

namespace t2s::test {

// A fresh, empty directory under the build's test-work folder, unique per test.
std::filesystem::path scratch_dir(const std::string& name);

struct RunResult {
  int exit_code = -1;   // -1 when killed by a signal
  int signal = 0;
  std::string output;   // stdout and stderr together
};
// Runs a shell command line, capturing output.
RunResult run_command(const std::string& command);
// Runs `think2sing ARGS`.
RunResult run_think2sing(const std::string& args);

// Debian's interpreter, which has python3-numpy/scipy (a python3 earlier on PATH may not).
inline constexpr const char* kPython = "/usr/bin/python3";

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& bytes);

}  // namespace t2s::test
