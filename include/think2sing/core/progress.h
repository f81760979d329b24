#pragma once
// The library-level progress callback shared by the CLI's progress bar, the
// server's event stream and the tests.
//
// A long-running library function takes a `const Progress&` and calls
// `progress(step, total, message)` as it advances: step in [0, total], total > 0
// (total may be 0 when unknown). Calls come from the thread doing the work.
#include <cstdint>
#include <functional>
#include <string_view>

namespace t2s {

using ProgressFn = std::function<void(std::int64_t step, std::int64_t total, std::string_view message)>;

// A nullable progress sink. Default-constructed: reports go nowhere.
class Progress {
 public:
  Progress() = default;
  Progress(ProgressFn fn) : fn_(std::move(fn)) {}  // NOLINT: implicit on purpose

  void operator()(std::int64_t step, std::int64_t total, std::string_view message = {}) const {
    if (fn_) fn_(step, total, message);
  }
  explicit operator bool() const { return static_cast<bool>(fn_); }

  // A sub-range view: steps [0, sub_total] of the child map to [offset, offset + span]
  // of this progress, whose total is `total`. Lets a stage report inside a pipeline.
  Progress slice(std::int64_t offset, std::int64_t span, std::int64_t total) const;

 private:
  ProgressFn fn_;
};

}  // namespace t2s
