#pragma once
// A glTF 2.0 binary container under construction: one buffer, bufferViews aligned to 4 bytes,
// accessors with the min/max the specification requires, and the JSON document, written out as
// the two GLB chunks (JSON padded with spaces, BIN with zeros).
//
// Not thread-safe per object.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace t2s {

class GlbBuilder {
 public:
  using Json = nlohmann::ordered_json;

  // glTF constants.
  static constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
  static constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;

  GlbBuilder();

  // The document: add nodes, meshes, ... directly. "buffers", "bufferViews" and "accessors" are
  // managed by the builder.
  Json& json() { return json_; }

  // Appends raw bytes as a new bufferView; target 0 = none (animation data, sparse parts).
  int add_view(const void* data, std::size_t bytes, int target = 0);

  // A float accessor of `count` elements of `type` ("SCALAR", "VEC3", "VEC4", "MAT4"), with
  // per-component min/max when `bounds`.
  int add_float_accessor(const std::vector<float>& values, const char* type, int target, bool bounds);
  // A sparse float accessor: `count` elements, all zero except `indices` (ascending) whose
  // elements are `values` [indices.size() * components]; always with min/max (zeros included).
  int add_sparse_float_accessor(std::size_t count, const char* type, const std::vector<std::uint32_t>& indices,
                                const std::vector<float>& values);
  // An integer accessor (UNSIGNED_BYTE/SHORT/INT) of `count` elements, raw little-endian bytes.
  int add_integer_accessor(const void* data, std::size_t count, int component_type, const char* type, int target);

  // The .glb bytes.
  std::string finish();

 private:
  Json json_;
  std::string bin_;
};

// The GLB container's magic and chunk types.
inline constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
inline constexpr std::uint32_t kGlbJsonChunk = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t kGlbBinChunk = 0x004E4942;   // "BIN\0"

// The .glb bytes of a document: header, the JSON chunk padded with spaces, the BIN chunk padded
// with zeros (GlbBuilder::finish, and the avatar written back with its animation).
std::string glb_container(const std::string& json_text, std::string bin);

// Number of components of an accessor type.
std::size_t glb_components(const char* type);

}  // namespace t2s
