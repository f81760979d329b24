#include "think2sing/core/progress.h"

namespace t2s {

Progress Progress::slice(std::int64_t offset, std::int64_t span, std::int64_t total) const {
  if (!fn_) return {};
  ProgressFn parent = fn_;
  return Progress([parent, offset, span, total](std::int64_t step, std::int64_t sub_total,
                                                std::string_view message) {
    std::int64_t mapped = offset;
    if (sub_total > 0) mapped += span * step / sub_total;
    parent(mapped, total, message);
  });
}

}  // namespace t2s
