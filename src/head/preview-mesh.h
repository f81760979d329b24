#pragma once
// A lighter face list for the preview video of a dense scan: each group of faces simplified on its
// own (meshoptimizer's edge collapse, Debian's libmeshoptimizer-dev) to a share of its triangles,
// over the same vertices. The collapses only remove vertices, so every expression and pose drives
// the lighter list unchanged; the borders between groups (and the mesh's own, such as the lips'
// and eyelids' edges) are locked, so groups meet without cracks and those edges keep their shape.
#include <array>
#include <vector>

#include "think2sing/head/linear-head-model.h"

namespace t2s {

// group[f]: the group of face f; keep[g]: the share of group g's triangles to keep, in (0, 1]
// (1 = as they are). A group stops short of its share where a further collapse would move the
// surface by more than `max_error_m` metres.
std::vector<std::array<int, 3>> simplify_for_preview(const LinearHeadModelData& d, const std::vector<int>& group,
                                                     const std::vector<float>& keep, float max_error_m);

}  // namespace t2s
