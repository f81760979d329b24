#include "glb-builder.h"

#include <algorithm>
#include <limits>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

// Per-component min and max of `count` elements; zeros take part when `with_zero`.
void bounds(const float* values, std::size_t count, std::size_t comps, bool with_zero, GlbBuilder::Json& acc) {
  std::vector<float> lo(comps, std::numeric_limits<float>::infinity()), hi(comps, -std::numeric_limits<float>::infinity());
  if (with_zero) {
    std::fill(lo.begin(), lo.end(), 0.0f);
    std::fill(hi.begin(), hi.end(), 0.0f);
  }
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t c = 0; c < comps; ++c) {
      lo[c] = std::min(lo[c], values[i * comps + c]);
      hi[c] = std::max(hi[c], values[i * comps + c]);
    }
  }
  acc["min"] = lo;
  acc["max"] = hi;
}

}  // namespace

std::size_t glb_components(const char* type) {
  const std::string t = type;
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4") return 4;
  if (t == "MAT4") return 16;
  throw InternalError("glb: unknown accessor type " + t);
}

GlbBuilder::GlbBuilder() {
  json_["asset"] = {{"version", "2.0"}, {"generator", "think2sing " THINK2SING_VERSION}};
  json_["buffers"] = Json::array();
  json_["bufferViews"] = Json::array();
  json_["accessors"] = Json::array();
}

int GlbBuilder::add_view(const void* data, std::size_t bytes, int target) {
  while (bin_.size() % 4 != 0) bin_.push_back('\0');
  Json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
  if (target) view["target"] = target;
  bin_.append(static_cast<const char*>(data), bytes);
  json_["bufferViews"].push_back(std::move(view));
  return static_cast<int>(json_["bufferViews"].size()) - 1;
}

int GlbBuilder::add_float_accessor(const std::vector<float>& values, const char* type, int target, bool with_bounds) {
  const std::size_t comps = glb_components(type);
  if (values.empty() || values.size() % comps != 0) throw InternalError("glb: float accessor of bad size");
  const std::size_t count = values.size() / comps;
  Json acc = {{"bufferView", add_view(values.data(), values.size() * sizeof(float), target)},
              {"componentType", kFloat},
              {"count", count},
              {"type", type}};
  if (with_bounds) bounds(values.data(), count, comps, false, acc);
  json_["accessors"].push_back(std::move(acc));
  return static_cast<int>(json_["accessors"].size()) - 1;
}

int GlbBuilder::add_sparse_float_accessor(std::size_t count, const char* type, const std::vector<std::uint32_t>& indices,
                                          const std::vector<float>& values) {
  const std::size_t comps = glb_components(type);
  if (indices.empty() || values.size() != indices.size() * comps) throw InternalError("glb: sparse accessor of bad size");
  Json acc = {{"componentType", kFloat}, {"count", count}, {"type", type}};
  bounds(values.data(), indices.size(), comps, indices.size() < count, acc);
  acc["sparse"] = {{"count", indices.size()},
                   {"indices", {{"bufferView", add_view(indices.data(), indices.size() * 4)}, {"componentType", kUnsignedInt}}},
                   {"values", {{"bufferView", add_view(values.data(), values.size() * sizeof(float))}}}};
  json_["accessors"].push_back(std::move(acc));
  return static_cast<int>(json_["accessors"].size()) - 1;
}

int GlbBuilder::add_integer_accessor(const void* data, std::size_t count, int component_type, const char* type,
                                     int target) {
  const std::size_t size = component_type == kUnsignedByte ? 1 : component_type == kUnsignedShort ? 2 : 4;
  Json acc = {{"bufferView", add_view(data, count * glb_components(type) * size, target)},
              {"componentType", component_type},
              {"count", count},
              {"type", type}};
  json_["accessors"].push_back(std::move(acc));
  return static_cast<int>(json_["accessors"].size()) - 1;
}

std::string glb_container(const std::string& json_text, std::string bin) {
  std::string text = json_text;
  while (text.size() % 4 != 0) text.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  const std::size_t total = 12 + 8 + text.size() + 8 + bin.size();
  std::string out;
  out.reserve(total);
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kGlbJsonChunk);
  out += text;
  put_u32(out, static_cast<std::uint32_t>(bin.size()));
  put_u32(out, kGlbBinChunk);
  out += bin;
  return out;
}

std::string GlbBuilder::finish() {
  while (bin_.size() % 4 != 0) bin_.push_back('\0');
  json_["buffers"] = Json::array({{{"byteLength", bin_.size()}}});
  return glb_container(json_.dump(), bin_);
}

}  // namespace t2s
