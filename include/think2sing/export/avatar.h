#pragma once
// The user's own avatar driven by a motion: a glTF 2.0 binary or VRM (0.x and 1.0 are .glb files)
// with ARKit-named morph targets, written back untouched but for one added animation
// ("think2sing"): per frame, the weights of every morph target that names an ARKit channel (names
// matched by head/arkit-weights.h's arkit_key: jawOpen, JawOpen, jaw_open, mouthSmile_L and
// mouthSmileLeft are one channel; a prefix up to the last '.' is ignored, as Blender writes
// "blendShape1.jawOpen"), and the rotation of the head bone (VRM humanoid head, else neck; else a
// node named head or neck) by R(global) * R(neck) of the motion. Targets named by VRM
// expressions (VRM 0.x blendShapeGroups, VRM 1.0 custom expressions) with ARKit names count too.
// Morph weights are arkit_weights(), the same numbers livelink.csv holds.
//
// Untouched: the input's JSON values other than the appended animation, accessors, bufferViews
// and buffer length, and its binary chunk byte for byte (the animation's data goes after it).
//
// Bad files are user errors naming the file, with nothing written: not glTF, a truncated or
// overlong chunk, references out of range (tinygltf's check), morph targets whose length is not the
// mesh's, data outside the file, and an avatar without one ARKit-named target.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct AvatarReport {
  std::array<bool, kArkitChannels> found{};  // channels some morph target of the avatar names
  std::size_t targets_driven = 0;            // morph targets animated (over all meshes)
  std::string head_node;                     // the node rotated, or empty (none found)
  std::size_t frames = 0;
  std::vector<std::string> found_names() const;    // ARKit spelling, Live Link order
  std::vector<std::string> missing_names() const;
};

// Reads `avatar`, writes the driven copy to `out` atomically. `made_for`: the head the motion was
// made for (its ARKit names). Throws InputError naming `avatar` for a bad file (see above).
AvatarReport write_driven_avatar(const std::filesystem::path& avatar, const std::filesystem::path& out,
                                 const MotionSequence& motion, const HeadModel& made_for);

// One line for the user: how many of the 52 channels the avatar has, the missing ones by name, the
// head bone turned (or that none was found).
std::string avatar_summary(const AvatarReport& report, const std::filesystem::path& avatar);

// What an avatar offers, without writing anything (the same checks).
AvatarReport inspect_avatar(const std::filesystem::path& avatar);

// An avatar read and checked once, driven later: `animate` opens it before its long stages (a bad
// file fails first) and writes the driven copy at the end without reading the file again.
class AvatarFile {
 public:
  explicit AvatarFile(const std::filesystem::path& avatar);  // InputError naming it (see above)
  ~AvatarFile();
  AvatarFile(AvatarFile&&) noexcept;
  AvatarFile& operator=(AvatarFile&&) noexcept;

  AvatarReport report() const;
  // Writes the driven copy to `out` atomically. Once: the animation is appended to this copy, so
  // the object is used up (call on an rvalue: std::move(avatar).write_driven(...)).
  AvatarReport write_driven(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& made_for) &&;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace t2s
