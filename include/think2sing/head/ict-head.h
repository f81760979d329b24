#pragma once
// The ICT head: ICT-FaceKit's generic neutral face (USC ICT, MIT licence; assets/heads/LICENSE-ICT-FaceKit),
// a light-stage scan with face, scalp and neck, mouth socket, gums and tongue, 32 teeth, eyeballs
// with irises and pupils, and eyelashes, and its ARKit-named expression shapes (51 of ARKit's 52:
// the scan has no tongueOut). scripts/convert-ict-facekit.py turns the kit's OBJ files into one
// head file, found like the default model (core/data-path.h: $THINK2SING_HEADS,
// <binary>/../share/think2sing/heads, the source tree's assets/heads). docs/HEAD.md.
//
// As a LinearHeadModel: no shape basis; the expressions are ARKit blendshapes in Live Link's order
// (jawOpen among them: the jaw opens by its blendshape, not a joint; head/arkit-weights.h drives a
// motion made for t2s-head-v1 onto it); the head and neck rotate rigidly about t2s-head-v1's neck
// joint, blended into the root over the neck; the eyeballs follow the eye joints; per-vertex
// albedo by part (skin, lips, mouth socket, gums and tongue, teeth, sclera, iris, pupil, lashes),
// the mouth's inside darkening with depth (and named, for the renderer's light through the lips:
// HeadModel::mouth_inside()); a lighter face list for the preview video (preview_faces(), 41 % of
// the faces: head/preview-mesh.h).
#include <filesystem>
#include <memory>
#include <string_view>

#include "think2sing/head/linear-head-model.h"

namespace t2s {

inline constexpr std::string_view kIctHeadId = "ict-facekit";
inline constexpr std::string_view kIctHeadFile = "ict-facekit.t2shead";

// Parts of the head file, by id (the file's "parts" list, in this order).
enum class HeadPart : std::uint8_t {
  kSkin, kLips, kMouthSocket, kGumsTongue, kTeeth, kSclera, kIris, kPupil, kLashes, kEyeSocket
};
inline constexpr std::size_t kNumHeadParts = 10;

struct HeadFile {
  LinearHeadModelData data;
  std::vector<HeadPart> parts;  // [V]
};

// Reads and checks a head file; throws InputError naming the file and the problem.
HeadFile read_head_file(const std::filesystem::path& path);

// The ICT head from the installed head file, built once per process and shared (thread-safe).
// Throws UserError naming the folders searched when no head file is installed.
std::shared_ptr<const LinearHeadModel> make_ict_head();

// The part of every vertex of the ICT head (make_ict_head()'s file).
const std::vector<HeadPart>& ict_head_parts();

}  // namespace t2s
