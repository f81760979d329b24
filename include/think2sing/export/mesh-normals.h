#pragma once
// Smooth vertex normals of a triangle mesh, as every exported format carries them.
#include <array>
#include <cstddef>
#include <vector>

namespace t2s {

// Area-weighted vertex normals: positions [V * 3] -> out [V * 3], unit length. Faces are
// counter-clockwise seen from outside (normals point out). A vertex on no face, or only on
// degenerate faces, gets (0, 0, 1). Thread-safe (pure function).
void vertex_normals(const float* positions, std::size_t num_vertices, const std::vector<std::array<int, 3>>& faces,
                    float* out);

}  // namespace t2s
