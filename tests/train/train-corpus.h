#pragma once
// A 12-song synthetic dataset made once (under a file lock, shared by the ctest processes of the
// train tests) and reused while the binary that made it is unchanged.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "test-support.h"

namespace t2s::test {

// Returns data/ of the dataset, or throws std::runtime_error with the failing command's output.
inline std::filesystem::path train_dataset() {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(T2S_TEST_WORK) / "train-corpus";
  fs::create_directories(root.parent_path());
  const std::string stamp = std::to_string(fs::last_write_time(T2S_BINARY).time_since_epoch().count());
  int lock = ::open((root.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  std::string error;
  if (!fs::exists(root / "done") || read_file(root / "done") != stamp) {
    fs::remove_all(root);
    fs::create_directories(root);
    for (const std::string& args : {"synth --songs 12 --seed 7 -o " + (root / "corpus").string(),
                                    "dataset build " + (root / "corpus").string() + " -o " + (root / "data").string()}) {
      auto r = run_think2sing("-q " + args);
      if (r.exit_code != 0) {
        error = "think2sing " + args + " failed: " + r.output;
        break;
      }
    }
    if (error.empty()) write_file(root / "done", stamp);
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  if (!error.empty()) throw std::runtime_error(error);
  return root / "data";
}

}  // namespace t2s::test
