#include <gtest/gtest.h>

#include "think2sing/motion/arkit-range.h"

namespace t2s {
namespace {

TEST(ArkitRange, ANegativeWeightMovesToTheOppositeChannelAndEveryWeightIsClamped) {
  const std::vector<std::string> names = {"eyeBlinkLeft", "eyeWideLeft", "mouthSmileLeft", "mouthFrownLeft",
                                          "browInnerUp",  "browDownLeft", "browDownRight", "jawForward"};
  // frame 0: blink -0.075 (-> eyeWide), smile -0.021 (-> frown 0.1 + 0.021), browInnerUp -0.079 (-> both
  // browDowns), jawForward 1.4 (clamped); frame 1: already in range, unchanged
  std::vector<float> x = {-0.075f, 0.2f, -0.021f, 0.1f, -0.079f, 0.0f, 0.95f, 1.4f,
                          0.5f,    0.0f, 0.3f,    0.0f, 0.2f,    0.1f, 0.1f,  0.0f};
  fold_to_arkit_range(x.data(), 2, names.size(), names);
  EXPECT_FLOAT_EQ(x[0], 0.0f);
  EXPECT_FLOAT_EQ(x[1], 0.275f);
  EXPECT_FLOAT_EQ(x[2], 0.0f);
  EXPECT_FLOAT_EQ(x[3], 0.121f);
  EXPECT_FLOAT_EQ(x[4], 0.0f);
  EXPECT_FLOAT_EQ(x[5], 0.079f);
  EXPECT_FLOAT_EQ(x[6], 1.0f);  // 0.95 + 0.079, clamped
  EXPECT_FLOAT_EQ(x[7], 1.0f);
  const std::vector<float> in_range = {0.5f, 0.0f, 0.3f, 0.0f, 0.2f, 0.1f, 0.1f, 0.0f};
  EXPECT_EQ(std::vector<float>(x.begin() + 8, x.end()), in_range);
}

TEST(ArkitRange, AnUnnamedOrFlameBasisIsLeftAlone) {
  const std::vector<std::string> names = {"expr0", "expr1"};
  std::vector<float> x = {-2.0f, 3.0f};
  fold_to_arkit_range(x.data(), 1, 2, names);
  EXPECT_EQ(x, (std::vector<float>{-2.0f, 3.0f}));
  MotionSequence m = MotionSequence::zeros(1, 2, 30.0f, "flame");
  m.expression = {-2.0f, 3.0f};
  fold_to_arkit_range(m);  // no names
  EXPECT_EQ(m.expression, (std::vector<float>{-2.0f, 3.0f}));
}

}  // namespace
}  // namespace t2s
