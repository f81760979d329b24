// The window layout of long songs (model/window-sampler.h): passes of windows that share no frame,
// cross-fade weights that sum to 1, hold weights on the frames earlier passes made, batch sizes.
#include <gtest/gtest.h>

#include "model/window-sampler.h"
#include "think2sing/model/generator.h"

namespace t2s::model {
namespace {

TEST(WindowLayout, PassesHoldWindowsThatShareNoFrame) {
  for (int frames : {120, 200, 576, 1000, 1801}) {
    const WindowLayout layout(frames, 120, window_starts(frames, 120, 30));
    int seen = 0;
    for (const auto& pass : layout.passes()) {
      seen += static_cast<int>(pass.size());
      for (std::size_t i = 0; i < pass.size(); ++i)
        for (std::size_t j = i + 1; j < pass.size(); ++j)
          EXPECT_GE(std::abs(layout.starts()[pass[i]] - layout.starts()[pass[j]]), 120) << frames;
    }
    EXPECT_EQ(seen, layout.windows());
    EXPECT_LE(layout.passes().size(), 3u) << frames;
  }
  // the even windows first, then the odd ones (570 frames: six windows 90 apart; at 576 a seventh,
  // shifted back to end at the last frame, shares frames with two windows and makes a third pass)
  const WindowLayout layout(570, 120, window_starts(570, 120, 30));
  ASSERT_EQ(layout.passes().size(), 2u);
  EXPECT_EQ(layout.passes()[0], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(layout.passes()[1], (std::vector<int>{1, 3, 5}));
}

TEST(WindowLayout, CrossFadeOfEqualWindowsIsTheValueAndJoinsAreSmooth) {
  const int T = 576, L = 120;  // seven windows, the last sharing 114 frames with the one before
  const WindowLayout layout(T, L, window_starts(T, L, 30));
  // every window holds the frame index: the cross-fade must give it back exactly where they agree
  auto values = torch::empty({layout.windows(), L, 1});
  for (int w = 0; w < layout.windows(); ++w)
    values[w].copy_(torch::arange(layout.starts()[w], layout.starts()[w] + L, torch::kFloat32).view({L, 1}));
  const auto fused = layout.cross_fade(values);
  EXPECT_LT((fused.squeeze(1) - torch::arange(T, torch::kFloat32)).abs().max().item<float>(), 1e-3f);
  // two windows that disagree by a constant: the fused value moves from one to the other without a step
  auto step = torch::zeros({layout.windows(), L, 1});
  for (int w = 1; w < layout.windows(); w += 2) step[w].fill_(1.0f);
  const auto mixed = layout.cross_fade(step).squeeze(1);
  const auto jumps = (mixed.narrow(0, 1, T - 1) - mixed.narrow(0, 0, T - 1)).abs();
  // a raised cosine over n shared frames steps by at most ~pi / (2 (n + 1)): n >= 30 here
  EXPECT_LT(jumps.max().item<float>(), 0.06f);
}

TEST(WindowLayout, HoldWeightsAreOneAtTheEdgeAndFallOverTheCoveredSpan) {
  const int T = 576, L = 120;
  const WindowLayout layout(T, L, window_starts(T, L, 30));
  auto covered = torch::zeros({T}, torch::kBool);
  covered.narrow(0, 0, 120).fill_(true);    // window 0
  covered.narrow(0, 180, 120).fill_(true);  // window 2
  const auto hold = layout.hold_weights(covered, {1}).squeeze(2)[0];  // window 1: frames 90..209
  EXPECT_GT(hold[0].item<float>(), 0.99f);
  EXPECT_LT(hold[29].item<float>(), 0.01f);
  EXPECT_EQ(hold[30].item<float>(), 0.0f);
  EXPECT_EQ(hold[89].item<float>(), 0.0f);
  EXPECT_LT(hold[90].item<float>(), 0.01f);
  EXPECT_GT(hold[119].item<float>(), 0.99f);
  for (int i = 1; i < 30; ++i) EXPECT_LT(hold[i].item<float>(), hold[i - 1].item<float>());
}

TEST(WindowLayout, BatchesAreEvenAndDependOnTheCountAlone) {
  EXPECT_EQ(batch_size(1, 16), 1);
  EXPECT_EQ(batch_size(2, 16), 1);   // two batches of one: two workers
  EXPECT_EQ(batch_size(3, 16), 2);   // [2, 1]
  EXPECT_EQ(batch_size(10, 16), 5);  // two of 5
  EXPECT_EQ(batch_size(40, 16), 10); // 3 batches would do; 4 keep two workers even
  EXPECT_EQ(batch_size(100, 16), 13);
}

}  // namespace
}  // namespace t2s::model
