#include "think2sing/core/quantile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "think2sing/core/error.h"

namespace t2s {

std::vector<float> column_abs_quantile(const std::vector<float>& x, std::size_t cols, double q, float fallback) {
  if (cols == 0 || x.size() % cols)
    throw InternalError("column_abs_quantile: " + std::to_string(x.size()) + " values are not rows of " + std::to_string(cols));
  const std::size_t rows = x.size() / cols;
  std::vector<float> out(cols, fallback);
  if (rows == 0) return out;
  const auto k = std::min(rows - 1, static_cast<std::size_t>(std::floor(std::clamp(q, 0.0, 1.0) * double(rows - 1))));
  std::vector<float> col(rows);
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t t = 0; t < rows; ++t) col[t] = std::abs(x[t * cols + c]);
    std::nth_element(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(k), col.end());
    out[c] = col[k];
  }
  return out;
}

}  // namespace t2s
