// Issue 7 acceptance (slow): training `small` for a few hundred steps on the 12-song synthetic
// dataset lowers the held-out x0 loss by at least 50 % from step 0, for every variant.
#include <gtest/gtest.h>

#include <cstdio>

#include "test-support.h"
#include "think2sing/train/trainer.h"
#include "train-corpus.h"

namespace t2s {
namespace {

class TrainVariant : public ::testing::TestWithParam<std::string> {};

TEST_P(TrainVariant, HeldOutX0LossHalves) {
  const auto data = test::train_dataset();
  TrainOptions o;
  o.data_dir = data;
  o.output_dir = test::scratch_dir("train-slow-" + GetParam());
  o.preset = "small";
  o.variant = GetParam();
  o.steps = 300;
  o.batch_size = 8;
  o.window = 32;
  o.checkpoint_every = 300;
  o.eval_every = 100;
  o.log_every = 10;
  o.eval_windows = 32;
  o.seed = 11;
  TrainResult r = train_generator(o);
  ASSERT_GE(r.heldout.size(), 2u);
  ASSERT_EQ(r.heldout.front().first, 0);
  const double first = r.heldout.front().second, last = r.heldout.back().second;
  std::printf("variant %s: %lld parameters, held-out x0 MSE %.4f -> %.4f (%.1f %% lower) in %.1f s\n", GetParam().c_str(),
              static_cast<long long>(r.parameters), first, last, 100.0 * (1.0 - last / first), r.seconds);
  EXPECT_LE(last, 0.5 * first);
}

INSTANTIATE_TEST_SUITE_P(Variants, TrainVariant, ::testing::Values("full", "direct-flame", "lyrics-sub", "no-sub", "regression"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace t2s
