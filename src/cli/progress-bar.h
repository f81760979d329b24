#pragma once
// The CLI's progress bar on stderr: label, bar, percent, count, rate, ETA, message.
// Drawn only when stderr is a terminal, not --quiet, and the step has run for over ~2 s
// (short steps stay silent). Thread-safe through the log's status line.
#include <chrono>
#include <mutex>
#include <string>

#include "think2sing/core/progress.h"

namespace t2s::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, std::string unit = "it");
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // The callback to hand to library functions.
  Progress progress();
  // Clears the bar (a finished step leaves no bar behind).
  void finish();

  // Formats one bar line (exposed for tests): width-independent, no terminal codes.
  static std::string format(const std::string& label, std::int64_t step, std::int64_t total, double elapsed_s,
                            const std::string& unit, std::string_view message);

 private:
  void update(std::int64_t step, std::int64_t total, std::string_view message);

  std::string label_;
  std::string unit_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace t2s::cli
