#pragma once
// Integers read from JSON that anything may have written (records, configs, checkpoint headers).
// nlohmann's get<int>() of 1e30, or of an integer beyond int's range, is undefined behaviour;
// json_integer checks the kind and the range first.
#include <cstdint>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

namespace t2s {

// `v` as T when it is a JSON integer (not a float) that T holds; nullopt otherwise.
template <typename T>
std::optional<T> json_integer(const nlohmann::json& v) {
  constexpr auto lo = static_cast<std::int64_t>(std::numeric_limits<T>::min());
  constexpr auto hi = static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  if (v.is_number_unsigned()) {
    const auto x = v.get<std::uint64_t>();
    if (x <= hi) return static_cast<T>(x);
  } else if (v.is_number_integer()) {
    const auto x = v.get<std::int64_t>();
    if (x >= lo && (x < 0 || static_cast<std::uint64_t>(x) <= hi)) return static_cast<T>(x);
  }
  return std::nullopt;
}

}  // namespace t2s
