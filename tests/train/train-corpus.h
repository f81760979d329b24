#pragma once
// A 12-song synthetic dataset made once for the train tests (see test::shared_test_data), and the
// losses of a run's metrics.jsonl.
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "test-support.h"

namespace t2s::test {

// Returns data/ of the dataset, or throws std::runtime_error with the failing command's output.
inline std::filesystem::path train_dataset() {
  std::string error;
  auto root = shared_test_data("train-corpus", {"synth --songs 12 --seed 7 --lyric-overlap -o {root}/corpus",
                                                "dataset build {root}/corpus -o {root}/data"}, &error);
  if (!error.empty()) throw std::runtime_error(error);
  return root / "data";
}

// step -> the value of `key` in every record of a metrics.jsonl that has it
inline std::map<int, double> metric_by_step(const std::filesystem::path& metrics, const std::string& key) {
  std::map<int, double> out;
  std::ifstream in(metrics);
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    if (j.contains(key)) out[j["step"].get<int>()] = j[key].get<double>();
  }
  return out;
}

// step -> training loss of every step record of a metrics.jsonl
inline std::map<int, double> step_losses(const std::filesystem::path& metrics) { return metric_by_step(metrics, "loss"); }

}  // namespace t2s::test
