#pragma once
// The built-in head t2s-head-v1, generated procedurally by our own code (no third-party mesh):
// a closed head-and-neck surface with eyelids over separate eyeballs, nose, lips with a mouth
// opening, chin, jaw, neck and a painted scalp; FLAME-like coordinates (y up, z toward the viewer,
// metres, head centred near the origin) and five FLAME joints. Its expression basis is 42
// localized ARKit-named blendshapes (weight 1 = the full ARKit pose); jaw opening is the jaw joint
// and gaze the eye joints. Deterministic: no randomness, the same version gives the same arrays.
// Design and measured figures: docs/HEAD.md.
#include <memory>
#include <string_view>

#include "think2sing/head/linear-head-model.h"

namespace t2s {

inline constexpr std::string_view kBuiltinHeadId = "t2s-head-v1";

// The arrays of t2s-head-v1 (built on every call; ~10 ms).
LinearHeadModelData build_builtin_head_data();

// The model, built once per process and shared (thread-safe).
std::shared_ptr<const LinearHeadModel> make_builtin_head();

}  // namespace t2s
