#pragma once
// A 12-song synthetic dataset made once for the train tests (see test::shared_test_data).
#include <filesystem>
#include <stdexcept>
#include <string>

#include "test-support.h"

namespace t2s::test {

// Returns data/ of the dataset, or throws std::runtime_error with the failing command's output.
inline std::filesystem::path train_dataset() {
  std::string error;
  auto root = shared_test_data("train-corpus", {"synth --songs 12 --seed 7 -o {root}/corpus",
                                                "dataset build {root}/corpus -o {root}/data"}, &error);
  if (!error.empty()) throw std::runtime_error(error);
  return root / "data";
}

}  // namespace t2s::test
