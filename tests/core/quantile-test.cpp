#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/core/quantile.h"

namespace t2s {
namespace {

TEST(ColumnAbsQuantile, TakesTheNearestRankBelowOfEachColumnsMagnitudes) {
  // two columns, 101 rows: column 0 is -0..-100, column 1 is 0..200 step 2
  std::vector<float> x;
  for (int t = 0; t <= 100; ++t) {
    x.push_back(-static_cast<float>(t));
    x.push_back(2.0f * static_cast<float>(t));
  }
  EXPECT_EQ(column_abs_quantile(x, 2, 0.99), (std::vector<float>{99.0f, 198.0f}));
  EXPECT_EQ(column_abs_quantile(x, 2, 1.0), (std::vector<float>{100.0f, 200.0f}));
  EXPECT_EQ(column_abs_quantile(x, 2, 0.0), (std::vector<float>{0.0f, 0.0f}));
  EXPECT_EQ(column_abs_quantile(x, 2, 0.5), (std::vector<float>{50.0f, 100.0f}));
  // 10 rows: floor(0.99 x 9) = 8, the ninth smallest, not the largest
  std::vector<float> ten;
  for (int t = 1; t <= 10; ++t) ten.push_back(static_cast<float>(t));
  EXPECT_EQ(column_abs_quantile(ten, 1, 0.99), (std::vector<float>{9.0f}));
  EXPECT_EQ(column_abs_quantile({}, 3, 0.99, 7.0f), (std::vector<float>{7.0f, 7.0f, 7.0f}));
  EXPECT_THROW(column_abs_quantile({1.0f, 2.0f, 3.0f}, 2, 0.5), InternalError);
}

}  // namespace
}  // namespace t2s
