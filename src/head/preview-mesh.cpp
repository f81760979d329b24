#include "preview-mesh.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

#include "think2sing/core/error.h"

namespace t2s {

std::vector<std::array<int, 3>> simplify_for_preview(const LinearHeadModelData& d, const std::vector<int>& group,
                                                     const std::vector<float>& keep, float max_error_m) {
  if (group.size() != d.faces.size()) throw InternalError("simplify_for_preview: one group per face");
  // meshoptimizer's error is relative to the mesh's extent
  float extent = 0.0f;
  for (int k = 0; k < 3; ++k) {
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t i = 0; i < d.num_vertices; ++i) lo = std::min(lo, d.v_template[i * 3 + k]), hi = std::max(hi, d.v_template[i * 3 + k]);
    extent = std::max(extent, hi - lo);
  }
  std::vector<std::array<int, 3>> out;
  for (std::size_t g = 0; g < keep.size(); ++g) {
    std::vector<unsigned> indices;
    for (std::size_t f = 0; f < d.faces.size(); ++f) {
      if (group[f] != static_cast<int>(g)) continue;
      for (int i : d.faces[f]) indices.push_back(static_cast<unsigned>(i));
    }
    if (indices.empty()) continue;
    if (keep[g] < 1.0f) {
      std::vector<unsigned> kept(indices.size());  // meshoptimizer may use every slot on the way
      const auto target = static_cast<std::size_t>(std::ceil(keep[g] * static_cast<float>(indices.size() / 3))) * 3;
      kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), d.v_template.data(), d.num_vertices,
                                   3 * sizeof(float), target, max_error_m / extent, meshopt_SimplifyLockBorder, nullptr));
      indices = std::move(kept);
    }
    for (std::size_t k = 0; k + 2 < indices.size(); k += 3) {
      out.push_back({static_cast<int>(indices[k]), static_cast<int>(indices[k + 1]), static_cast<int>(indices[k + 2])});
    }
  }
  return out;
}

}  // namespace t2s
