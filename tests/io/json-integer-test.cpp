// json_integer: integers in range pass, floats, strings and out-of-range values do not (where
// nlohmann's get<int>() would be undefined behaviour or wrap).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "think2sing/io/json-integer.h"

namespace t2s {
namespace {

using nlohmann::json;

TEST(JsonInteger, IntegersInRangeAreReturned) {
  EXPECT_EQ(json_integer<int>(json(42)), 42);
  EXPECT_EQ(json_integer<int>(json(-7)), -7);
  EXPECT_EQ(json_integer<int>(json::parse("2147483647")), std::numeric_limits<int>::max());
  EXPECT_EQ(json_integer<int>(json::parse("-2147483648")), std::numeric_limits<int>::min());
  EXPECT_EQ(json_integer<std::uint64_t>(json::parse("18446744073709551615")), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(json_integer<std::int64_t>(json::parse("-9223372036854775808")), std::numeric_limits<std::int64_t>::min());
}

TEST(JsonInteger, OutOfRangeFloatsAndOtherKindsAreRefused) {
  EXPECT_EQ(json_integer<int>(json::parse("2147483648")), std::nullopt);
  EXPECT_EQ(json_integer<int>(json::parse("-2147483649")), std::nullopt);
  EXPECT_EQ(json_integer<int>(json::parse("18446744073709551615")), std::nullopt);
  EXPECT_EQ(json_integer<std::uint32_t>(json(-1)), std::nullopt);
  EXPECT_EQ(json_integer<std::int64_t>(json::parse("18446744073709551615")), std::nullopt);
  EXPECT_EQ(json_integer<int>(json::parse("1e30")), std::nullopt);
  EXPECT_EQ(json_integer<int>(json(3.0)), std::nullopt);
  EXPECT_EQ(json_integer<int>(json("5")), std::nullopt);
  EXPECT_EQ(json_integer<int>(json(true)), std::nullopt);
  EXPECT_EQ(json_integer<int>(json(nullptr)), std::nullopt);
  EXPECT_EQ(json_integer<int>(json::array({1})), std::nullopt);
}

}  // namespace
}  // namespace t2s
