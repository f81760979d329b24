#pragma once
// Helpers shared by the tests: scratch directories and running the real binary.
#include <filesystem>
#include <string>
#include <vector>

namespace t2s::test {

// The folder `name` of the running test under the build's test-work folder (the test's full name is part of it,
// so tests that run at once never share one); scratch_path leaves it as it is, scratch_dir empties and creates it.
std::filesystem::path scratch_path(const std::string& name);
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

// Test data made by think2sing commands once per build of the binary and shared by the parallel
// ctest processes: under an exclusive file lock, runs each of `commands` (think2sing arguments in
// which "{root}" stands for T2S_TEST_WORK/name) unless the folder was already made by this very
// binary. Returns the folder; on a failing command returns it with `*error` set to its output.
std::filesystem::path shared_test_data(const std::string& name, const std::vector<std::string>& commands, std::string* error);

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& bytes);

}  // namespace t2s::test
