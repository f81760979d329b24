#include "motion-head-check.h"

#include <fmt/format.h>

#include "think2sing/core/error.h"

namespace t2s {

void check_motion_for_head(const MotionSequence& motion, const HeadModel& head) {
  const std::size_t e = motion.num_expressions;
  if (e > head.num_expressions()) {
    throw UserError(fmt::format("the motion has {} expression coefficients but head '{}' has {}", e, head.id(),
                                head.num_expressions()));
  }
  const auto& names = head.expression_names();
  if (motion.expression_names.empty() || names.empty()) return;
  for (std::size_t k = 0; k < e; ++k) {
    if (motion.expression_names[k] != names[k]) {
      throw UserError(fmt::format("expression coefficient {} of the motion is '{}' but head '{}' has '{}' there: "
                                  "the motion was made for another head",
                                  k, motion.expression_names[k], head.id(), names[k]));
    }
  }
}

std::vector<std::string> expression_target_names(const MotionSequence& motion, const HeadModel& head) {
  std::vector<std::string> out;
  const auto& names = head.expression_names();
  for (std::size_t k = 0; k < motion.num_expressions; ++k) {
    out.push_back(k < names.size() ? names[k] : fmt::format("exp_{:03d}", k));
  }
  return out;
}

}  // namespace t2s
