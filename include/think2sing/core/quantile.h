#pragma once
// Per-column quantiles of |x|: the one rule behind the model's neck knee (NormStats::neck_p99), the
// signed-intensity scale (intensity/motion-intensity.h) and `dataset stats`' neck table.
//
// Rule: of a column's n values sorted by magnitude, the one at index floor(q x (n - 1)) (the nearest
// rank at or below q, no interpolation), so q = 0 is the smallest |x|, q = 1 the largest.
#include <cstddef>
#include <vector>

namespace t2s {

// `rows_by_cols`: row-major [rows, cols]. Returns `cols` values; an empty input gives `fallback` for
// every column. Throws InternalError when the size is not a multiple of `cols`.
std::vector<float> column_abs_quantile(const std::vector<float>& rows_by_cols, std::size_t cols, double q,
                                       float fallback = 0.0f);

}  // namespace t2s
