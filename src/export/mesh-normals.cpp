#include "think2sing/export/mesh-normals.h"

#include <cmath>

namespace t2s {

void vertex_normals(const float* positions, std::size_t num_vertices, const std::vector<std::array<int, 3>>& faces,
                    float* out) {
  std::vector<double> acc(num_vertices * 3, 0.0);
  for (const auto& f : faces) {
    const float* a = positions + static_cast<std::size_t>(f[0]) * 3;
    const float* b = positions + static_cast<std::size_t>(f[1]) * 3;
    const float* c = positions + static_cast<std::size_t>(f[2]) * 3;
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    // The cross product's length is twice the area: summing it weights faces by area.
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (int i : f) {
      for (int k = 0; k < 3; ++k) acc[static_cast<std::size_t>(i) * 3 + k] += n[k];
    }
  }
  for (std::size_t v = 0; v < num_vertices; ++v) {
    const double* n = acc.data() + v * 3;
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float* o = out + v * 3;
    if (len > 1e-20) {
      for (int k = 0; k < 3; ++k) o[k] = static_cast<float>(n[k] / len);
    } else {
      o[0] = 0.0f;
      o[1] = 0.0f;
      o[2] = 1.0f;
    }
  }
}

}  // namespace t2s
