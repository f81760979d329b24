#pragma once
// Avatars for the --avatar tests, built from a face nobody here modelled: the ICT head's scanned
// mesh and expression shapes (ICT-FaceKit, MIT), packed the ways creators' files come — a plain
// glb with the kit's "_L"/"_R" names under a skeleton whose bones have rest rotations, a VRM 1.0
// whose unnamed targets are bound by ARKit-named custom expressions ("Perfect Sync"), a VRM 0.x with
// blendShapeGroups — with a material and an embedded PNG texture whose bytes must survive.
#include <string>
#include <vector>

#include "export/glb-builder.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/ict-head.h"

namespace t2s::test {

enum class AvatarKind { kGlb, kVrm1, kVrm0 };

// `channels`: the ARKit channels the avatar carries (its targets, in this order).
inline std::string make_avatar(AvatarKind kind, const std::vector<std::string>& channels) {
  const auto head = make_ict_head();
  const auto& d = head->data();
  GlbBuilder glb;
  auto& j = glb.json();
  const std::size_t v = d.num_vertices;
  const int pos = glb.add_float_accessor(d.v_template, "VEC3", GlbBuilder::kArrayBuffer, true);
  std::vector<std::uint32_t> idx;
  for (const auto& f : d.faces) idx.insert(idx.end(), f.begin(), f.end());
  const int ind = glb.add_integer_accessor(idx.data(), idx.size(), GlbBuilder::kUnsignedInt, "SCALAR", GlbBuilder::kElementArrayBuffer);
  std::vector<float> uv(v * 2);
  for (std::size_t i = 0; i < v; ++i) uv[i * 2] = d.v_template[i * 3] * 4.0f + 0.5f, uv[i * 2 + 1] = 0.5f - d.v_template[i * 3 + 1] * 4.0f;
  const int tex = glb.add_float_accessor(uv, "VEC2", GlbBuilder::kArrayBuffer, false);
  nlohmann::ordered_json targets = nlohmann::ordered_json::array(), names = nlohmann::ordered_json::array();
  for (const std::string& c : channels) {
    const auto& en = d.expression_names;
    const std::size_t k = static_cast<std::size_t>(std::find(en.begin(), en.end(), c) - en.begin());
    std::vector<std::uint32_t> moved;
    std::vector<float> delta;
    for (std::size_t i = 0; i < v; ++i) {
      const float dx = d.exprdirs[(i * 3) * d.num_expression + k], dy = d.exprdirs[(i * 3 + 1) * d.num_expression + k],
                  dz = d.exprdirs[(i * 3 + 2) * d.num_expression + k];
      if (dx == 0.0f && dy == 0.0f && dz == 0.0f) continue;
      moved.push_back(static_cast<std::uint32_t>(i));
      delta.insert(delta.end(), {dx, dy, dz});
    }
    targets.push_back({{"POSITION", glb.add_sparse_float_accessor(v, "VEC3", moved, delta)}});
    std::string name = c;  // the kit's spelling: mouthSmile_L
    for (const char* side : {"Left", "Right"}) {
      const std::string s(side);
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) name = name.substr(0, name.size() - s.size()) + "_" + s[0];
    }
    names.push_back(kind == AvatarKind::kGlb ? name : "Face." + std::to_string(targets.size() - 1));
  }
  // A 1x1 PNG texture (a real image file's bytes) on the skin material.
  static const unsigned char kPng[] = {
      0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00, 0x00, 0x00, 0x0D, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
      0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00, 0x00, 0x90, 0x77, 0x53, 0xDE, 0x00, 0x00, 0x00,
      0x0C, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9C, 0x63, 0x38, 0x31, 0xAD, 0x09, 0x00, 0x04, 0x0A, 0x01, 0xE1, 0x10,
      0x39, 0xEE, 0x84, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};
  const int image_view = glb.add_view(kPng, sizeof kPng);
  j["images"] = {{{"bufferView", image_view}, {"mimeType", "image/png"}, {"name", "skin"}}};
  j["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9729}}};
  j["textures"] = {{{"sampler", 0}, {"source", 0}}};
  j["materials"] = {{{"name", "Skin"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}}}};
  nlohmann::ordered_json prim = {{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", tex}}}, {"indices", ind}, {"material", 0}, {"targets", targets}};
  nlohmann::ordered_json mesh = {{"name", "Face"}, {"primitives", {prim}}};
  if (kind != AvatarKind::kVrm0) mesh["extras"] = {{"targetNames", names}};
  j["meshes"] = {mesh};
  // Skeleton: Armature (turned 90 degrees about x, as Blender's exports are) -> Hips -> Neck -> Head;
  // the face mesh a child of the armature.
  const double s = std::sqrt(0.5);
  j["nodes"] = {
      {{"name", "Armature"}, {"rotation", {s, 0.0, 0.0, s}}, {"children", {1, 4}}},
      {{"name", "Hips"}, {"rotation", {-s, 0.0, 0.0, s}}, {"translation", {0.0, -0.6, 0.0}}, {"children", {2}}},
      {{"name", "Neck"}, {"translation", {0.0, 0.5, 0.0}}, {"rotation", {0.0, 0.0, 0.0998, 0.995}}, {"children", {3}}},
      {{"name", "Head"}, {"translation", {0.0, 0.1, 0.0}}, {"rotation", {0.0, 0.0, -0.0998, 0.995}}},
      {{"name", "FaceMesh"}, {"mesh", 0}, {"rotation", {-s, 0.0, 0.0, s}}}};
  j["scenes"] = {{{"nodes", {0}}}};
  j["scene"] = 0;
  if (kind == AvatarKind::kVrm1) {
    nlohmann::ordered_json custom = nlohmann::ordered_json::object();
    for (std::size_t t = 0; t < channels.size(); ++t) {
      std::string perfect_sync = channels[t];  // "JawOpen", "MouthSmileLeft": Perfect Sync's spelling
      perfect_sync[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(perfect_sync[0])));
      custom[perfect_sync] = {{"morphTargetBinds", {{{"node", 4}, {"index", t}, {"weight", 1.0}}}}};
    }
    j["extensionsUsed"] = {"VRMC_vrm"};
    j["extensions"] = {{"VRMC_vrm", {{"specVersion", "1.0"},
                                     {"meta", {{"name", "ICT test head"}, {"authors", {"USC ICT (ICT-FaceKit)"}}, {"licenseUrl", "https://opensource.org/licenses/MIT"}}},
                                     {"humanoid", {{"humanBones", {{"hips", {{"node", 1}}}, {"neck", {{"node", 2}}}, {"head", {{"node", 3}}}}}}},
                                     {"expressions", {{"custom", custom}}}}}};
  } else if (kind == AvatarKind::kVrm0) {
    nlohmann::ordered_json groups = nlohmann::ordered_json::array();
    for (std::size_t t = 0; t < channels.size(); ++t) {
      std::string perfect_sync = channels[t];
      perfect_sync[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(perfect_sync[0])));
      groups.push_back({{"name", perfect_sync}, {"presetName", "unknown"}, {"binds", {{{"mesh", 0}, {"index", t}, {"weight", 100}}}}});
    }
    j["extensionsUsed"] = {"VRM"};
    j["extensions"] = {{"VRM", {{"specVersion", "0.0"},
                                {"humanoid", {{"humanBones", {{{"bone", "neck"}, {"node", 2}}, {{"bone", "head"}, {"node", 3}}}}}},
                                {"blendShapeMaster", {{"blendShapeGroups", groups}}}}}};
  }
  return glb.finish();
}

}  // namespace t2s::test
