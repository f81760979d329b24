#pragma once
// Motions with known properties on the built-in head, for the metric tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "think2sing/head/head-model.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::test {

inline constexpr float kFps = 30.0f;

inline std::shared_ptr<const HeadModel> builtin_head() { return load_head_model("t2s-head-v1"); }

inline const LinearHeadModel& linear(const HeadModel& head) {
  const auto* l = dynamic_cast<const LinearHeadModel*>(&head);
  EXPECT_NE(l, nullptr);
  return *l;
}

inline std::size_t expression_column(const HeadModel& head, const std::string& name) {
  const auto& names = head.expression_names();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return static_cast<std::size_t>(it - names.begin());
}

inline MotionSequence blank_motion(const HeadModel& head, std::size_t frames) {
  auto m = MotionSequence::zeros(frames, head.num_expressions(), kFps, head.id());
  m.expression_names = head.expression_names();
  return m;
}

// 1 on [a, b] seconds, 0 well outside, smoothstep ramps of `ramp` seconds centred on a and b.
inline float pulse(double t, double a, double b, double ramp = 0.3) {
  auto rise = [ramp](double x) {
    const double u = std::clamp(x / ramp + 0.5, 0.0, 1.0);
    return u * u * (3 - 2 * u);
  };
  return static_cast<float>(rise(t - a) * (1.0 - rise(t - b)));
}

// A singing-like motion: jaw, smile, brows, blinks and a swaying, nodding head, as smooth sums of
// sinusoids (`phase` shifts every component, so two phases give two different performances).
inline MotionSequence singing_motion(const HeadModel& head, std::size_t frames, double phase = 0.0) {
  auto m = blank_motion(head, frames);
  const std::size_t e = m.num_expressions;
  const std::size_t brow = expression_column(head, "browInnerUp"), smile_l = expression_column(head, "mouthSmileLeft"),
                    smile_r = expression_column(head, "mouthSmileRight"), blink = expression_column(head, "eyeBlinkLeft");
  for (std::size_t t = 0; t < frames; ++t) {
    const double s = t / static_cast<double>(kFps) + phase;
    m.jaw_pose[t * 3] = static_cast<float>(0.12 + 0.1 * std::sin(2 * M_PI * 1.7 * s) + 0.03 * std::sin(2 * M_PI * 4.1 * s));
    m.expression[t * e + brow] = static_cast<float>(0.4 + 0.4 * std::sin(2 * M_PI * 0.3 * s));
    m.expression[t * e + smile_l] = m.expression[t * e + smile_r] = static_cast<float>(0.3 + 0.3 * std::sin(2 * M_PI * 0.2 * s + 1));
    m.expression[t * e + blink] = static_cast<float>(std::pow(std::max(0.0, std::sin(2 * M_PI * 0.4 * s)), 8));
    m.neck_pose[t * 3 + 1] = static_cast<float>(0.2 * std::sin(2 * M_PI * 0.5 * s));
    m.neck_pose[t * 3] = static_cast<float>(0.05 * std::sin(2 * M_PI * 2.0 * s));
    m.global_pose[t * 3 + 2] = static_cast<float>(0.03 * std::sin(2 * M_PI * 0.1 * s));
  }
  return m;
}

}  // namespace t2s::test
