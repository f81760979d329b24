#pragma once
// FLAME from a user's .npz conversion of the official pickle (FLAME 2020 / 2023); see docs/HEAD.md
// for the keys and the one-line conversion.
#include <filesystem>
#include <memory>

#include "think2sing/head/linear-head-model.h"

namespace t2s {

// FLAME packs shape and expression into one `shapedirs`; without a separate `exprdirs` key the
// first kFlameShapeComponents columns are shape and the rest expression.
inline constexpr std::size_t kFlameShapeComponents = 300;

// Reads and checks the file. Throws InputError naming the file and the key for a missing key, a
// wrong shape or an out-of-range index. The model id is "flame:" + the path as given.
std::shared_ptr<const LinearHeadModel> load_flame_model(const std::filesystem::path& path);

}  // namespace t2s
