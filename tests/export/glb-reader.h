#pragma once
// Reading a .glb back in the tests: the two chunks, accessors (dense and sparse), and glTF's own
// skinning arithmetic (node TRS -> world matrices -> joint matrices * inverse bind matrices,
// morph targets added first), written from the glTF 2.0 specification independently of the
// exporter, so that a test can compare what any viewer computes with HeadModel::vertices().
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace t2s::test {

struct Glb {
  std::uint32_t version = 0, length = 0;
  nlohmann::json json;
  std::string bin;
};

inline std::uint32_t glb_u32(const std::string& s, std::size_t at) {
  if (at + 4 > s.size()) throw std::runtime_error("glb: truncated at byte " + std::to_string(at));
  std::uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// Parses the 12-byte header, the JSON chunk and the BIN chunk; throws std::runtime_error.
inline Glb parse_glb(const std::string& bytes) {
  Glb g;
  if (glb_u32(bytes, 0) != 0x46546C67) throw std::runtime_error("glb: bad magic");
  g.version = glb_u32(bytes, 4);
  g.length = glb_u32(bytes, 8);
  if (g.length != bytes.size()) throw std::runtime_error("glb: header length differs from the file size");
  const std::uint32_t json_len = glb_u32(bytes, 12);
  if (glb_u32(bytes, 16) != 0x4E4F534A) throw std::runtime_error("glb: first chunk is not JSON");
  if (json_len % 4 != 0) throw std::runtime_error("glb: JSON chunk not 4-byte aligned");
  g.json = nlohmann::json::parse(bytes.substr(20, json_len));
  const std::size_t bin_at = 20 + json_len;
  const std::uint32_t bin_len = glb_u32(bytes, bin_at);
  if (glb_u32(bytes, bin_at + 4) != 0x004E4942) throw std::runtime_error("glb: second chunk is not BIN");
  if (bin_len % 4 != 0 || bin_at + 8 + bin_len != bytes.size()) throw std::runtime_error("glb: bad BIN chunk length");
  g.bin = bytes.substr(bin_at + 8, bin_len);
  return g;
}

inline std::size_t glb_type_components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT4") return 16;
  throw std::runtime_error("glb: accessor type " + type);
}

// Raw element values of a bufferView region as doubles (tightly packed).
inline std::vector<double> glb_view_values(const Glb& g, int view, std::size_t offset, std::size_t n, int component_type) {
  const auto& bv = g.json.at("bufferViews").at(view);
  const std::size_t begin = bv.value("byteOffset", 0u) + offset;
  const std::size_t size = component_type == 5126 || component_type == 5125 ? 4 : component_type == 5123 ? 2 : 1;
  if (begin + n * size > bv.value("byteOffset", 0u) + bv.at("byteLength").get<std::size_t>() || begin + n * size > g.bin.size()) {
    throw std::runtime_error("glb: accessor overruns its bufferView");
  }
  std::vector<double> out(n);
  const char* p = g.bin.data() + begin;
  for (std::size_t i = 0; i < n; ++i) {
    switch (component_type) {
      case 5126: { float f; std::memcpy(&f, p + 4 * i, 4); out[i] = f; break; }
      case 5125: { std::uint32_t u; std::memcpy(&u, p + 4 * i, 4); out[i] = u; break; }
      case 5123: { std::uint16_t u; std::memcpy(&u, p + 2 * i, 2); out[i] = u; break; }
      case 5121: out[i] = static_cast<unsigned char>(p[i]); break;
      default: throw std::runtime_error("glb: component type " + std::to_string(component_type));
    }
  }
  return out;
}

// All components of an accessor, sparse substitution applied: [count * components].
inline std::vector<double> glb_accessor(const Glb& g, int index) {
  const auto& a = g.json.at("accessors").at(index);
  const std::size_t comps = glb_type_components(a.at("type"));
  const std::size_t count = a.at("count");
  const int ct = a.at("componentType");
  std::vector<double> out(count * comps, 0.0);
  if (a.contains("bufferView")) out = glb_view_values(g, a["bufferView"], a.value("byteOffset", 0u), count * comps, ct);
  if (a.contains("sparse")) {
    const auto& s = a["sparse"];
    const std::size_t n = s.at("count");
    const auto idx = glb_view_values(g, s["indices"]["bufferView"], s["indices"].value("byteOffset", 0u), n,
                                     s["indices"]["componentType"]);
    const auto val = glb_view_values(g, s["values"]["bufferView"], s["values"].value("byteOffset", 0u), n * comps, ct);
    for (std::size_t i = 0; i < n; ++i) {
      const auto at = static_cast<std::size_t>(idx[i]);
      if (at >= count) throw std::runtime_error("glb: sparse index out of range");
      for (std::size_t c = 0; c < comps; ++c) out[at * comps + c] = val[i * comps + c];
    }
  }
  return out;
}

// The skinned, morphed positions [V * 3] of mesh node `mesh_node` at keyframe `key` of animation 0
// (every channel's output at that key; a node without a channel keeps its own TRS).
inline std::vector<double> glb_skinned_vertices(const Glb& g, std::size_t key, int mesh_node = 0) {
  const auto& nodes = g.json.at("nodes");
  const std::size_t n = nodes.size();
  std::vector<Eigen::Vector3d> t(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> r(n, Eigen::Quaterniond::Identity());
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& node = nodes[i];
    if (node.contains("translation")) {
      t[i] = Eigen::Vector3d(node["translation"][0].get<double>(), node["translation"][1].get<double>(),
                             node["translation"][2].get<double>());
    }
    if (node.contains("rotation")) {
      r[i] = Eigen::Quaterniond(node["rotation"][3].get<double>(), node["rotation"][0].get<double>(),
                                node["rotation"][1].get<double>(), node["rotation"][2].get<double>());
    }
    for (int c : node.value("children", std::vector<int>{})) parent[c] = static_cast<int>(i);
  }
  const auto& mesh = g.json.at("meshes").at(nodes[mesh_node].at("mesh").get<int>());
  std::vector<double> morph = mesh.value("weights", std::vector<double>{});
  const auto& anim = g.json.at("animations").at(0);
  for (const auto& ch : anim.at("channels")) {
    const auto& sampler = anim["samplers"][ch["sampler"].get<int>()];
    const auto out = glb_accessor(g, sampler["output"]);
    const int node = ch["target"]["node"];
    const std::string path = ch["target"]["path"];
    if (path == "weights") {
      for (std::size_t k = 0; k < morph.size(); ++k) morph[k] = out.at(key * morph.size() + k);
    } else if (path == "rotation") {
      r[node] = Eigen::Quaterniond(out.at(key * 4 + 3), out[key * 4], out[key * 4 + 1], out[key * 4 + 2]);
    } else if (path == "translation") {
      t[node] = Eigen::Vector3d(out.at(key * 3), out[key * 3 + 1], out[key * 3 + 2]);
    }
  }
  // World matrices, parents first (the hierarchy is small: walk up each chain).
  auto world = [&](int i) {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    for (int k = i; k >= 0; k = parent[k]) {
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translate(t[k]);
      local.rotate(r[k].normalized());
      m = local * m;
    }
    return m;
  };
  const auto& skin = g.json.at("skins").at(nodes[mesh_node].at("skin").get<int>());
  const auto ibm = glb_accessor(g, skin.at("inverseBindMatrices"));
  std::vector<Eigen::Matrix4d> joint_matrix;
  for (std::size_t j = 0; j < skin["joints"].size(); ++j) {
    Eigen::Matrix4d inv;
    for (int c = 0; c < 16; ++c) inv(c % 4, c / 4) = ibm[j * 16 + c];  // column-major
    joint_matrix.push_back(world(skin["joints"][j]).matrix() * inv);
  }
  const auto& prim = mesh.at("primitives").at(0);
  auto pos = glb_accessor(g, prim["attributes"]["POSITION"]);
  const auto joints = glb_accessor(g, prim["attributes"]["JOINTS_0"]);
  const auto weights = glb_accessor(g, prim["attributes"]["WEIGHTS_0"]);
  if (prim.contains("targets")) {
    for (std::size_t k = 0; k < prim["targets"].size(); ++k) {
      if (morph[k] == 0.0) continue;
      const auto d = glb_accessor(g, prim["targets"][k]["POSITION"]);
      for (std::size_t i = 0; i < pos.size(); ++i) pos[i] += morph[k] * d[i];
    }
  }
  const std::size_t v = pos.size() / 3;
  std::vector<double> out(v * 3);
  for (std::size_t i = 0; i < v; ++i) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (int k = 0; k < 4; ++k) m += weights[i * 4 + k] * joint_matrix.at(static_cast<std::size_t>(joints[i * 4 + k]));
    const Eigen::Vector4d y = m * Eigen::Vector4d(pos[i * 3], pos[i * 3 + 1], pos[i * 3 + 2], 1.0);
    for (int c = 0; c < 3; ++c) out[i * 3 + c] = y[c];
  }
  return out;
}

}  // namespace t2s::test
