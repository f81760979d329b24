#include "think2sing/export/avatar.h"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>

#include "glb-builder.h"
#include "gltf-check.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/text-file.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr std::uint64_t kMaxAvatarBytes = 1ull << 30;  // 1 GiB
constexpr int kFloat = 5126;

struct Glb {
  Json json;
  std::string bin;
};

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t x;
  std::memcpy(&x, b.data() + at, 4);
  return x;
}

// One ARKit channel a morph target follows, scaled (a VRM expression's bind weight).
struct Binding {
  std::size_t channel;
  float factor;
};

class Avatar {
 public:
  explicit Avatar(const fs::path& path) : path_(path.string()) {
    read();
    map_targets();
    find_head();
  }

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(path_, problem); }

  AvatarReport report() const {
    AvatarReport r;
    for (const auto& [mesh, targets] : bindings_) {
      for (const auto& [target, binds] : targets) {
        ++r.targets_driven;
        for (const Binding& b : binds) r.found[b.channel] = true;
      }
    }
    if (head_node_ >= 0) r.head_node = node_name(head_node_);
    return r;
  }

  void write(const fs::path& out, const MotionSequence& motion, const HeadModel& made_for) {
    const ArkitWeights w = arkit_weights(motion, made_for);
    const std::size_t frames = w.frames;
    if (frames == 0) fail("the motion has no frames to animate it with");
    Json& j = glb_.json;
    std::string& bin = glb_.bin;
    auto align = [&] { bin.resize((bin.size() + 3) / 4 * 4, '\0'); };
    auto add_floats = [&](const std::vector<float>& v, std::size_t count, const char* type, bool bounds) {
      align();
      Json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", v.size() * 4}};
      bin.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
      j["bufferViews"].push_back(view);
      Json acc = {{"bufferView", j["bufferViews"].size() - 1}, {"componentType", kFloat}, {"count", count}, {"type", type}};
      if (bounds) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        acc["min"] = {*lo};
        acc["max"] = {*hi};
      }
      j["accessors"].push_back(acc);
      return j["accessors"].size() - 1;
    };
    if (!j.contains("bufferViews")) j["bufferViews"] = Json::array();
    if (!j.contains("accessors")) j["accessors"] = Json::array();
    if (!j.contains("buffers") || j["buffers"].empty()) j["buffers"] = Json::array({Json{{"byteLength", 0}}});

    std::vector<float> times(frames);
    for (std::size_t t = 0; t < frames; ++t) times[t] = static_cast<float>(t) / motion.fps;
    const std::size_t input = add_floats(times, frames, "SCALAR", true);
    Json samplers = Json::array(), channels = Json::array();
    // Morph weights: every node showing a driven mesh.
    const std::size_t nodes = j.contains("nodes") ? j["nodes"].size() : 0;
    for (std::size_t n = 0; n < nodes; ++n) {
      const Json& node = j["nodes"][n];
      if (!node.contains("mesh")) continue;
      const std::size_t mesh = node["mesh"].get<std::size_t>();
      const auto it = bindings_.find(mesh);
      if (it == bindings_.end()) continue;
      const std::size_t targets = target_count_.at(mesh);
      const Json& m = j["meshes"][mesh];
      std::vector<float> out(frames * targets, 0.0f);
      for (std::size_t t = 0; t < frames; ++t) {
        for (std::size_t k = 0; k < targets; ++k) {
          float x = m.contains("weights") && k < m["weights"].size() ? m["weights"][k].get<float>() : 0.0f;
          if (const auto b = it->second.find(k); b != it->second.end()) {
            x = 0.0f;
            for (const Binding& bind : b->second) x += bind.factor * w.weight(t, bind.channel);
            x = std::clamp(x, 0.0f, 1.0f);
          }
          out[t * targets + k] = x;
        }
      }
      samplers.push_back({{"input", input}, {"output", add_floats(out, frames * targets, "SCALAR", false)},
                          {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", n}, {"path", "weights"}}}});
    }
    // The head bone: world rotation D * W, D = R(global) R(neck) in the avatar's frame.
    if (head_node_ >= 0) {
      const Eigen::Quaterniond rest = local_rotation(head_node_), world = world_rotation(head_node_);
      std::vector<float> quats(frames * 4);
      for (std::size_t t = 0; t < frames; ++t) {
        const HeadPose pose = HeadModel::frame_pose(motion, t, {});
        Eigen::Quaterniond d = quaternion(pose.global) * quaternion(pose.neck);
        if (faces_minus_z_) d = Eigen::Quaterniond(d.w(), -d.x(), d.y(), -d.z());  // VRM 0.x looks along -z
        const Eigen::Quaterniond local = (rest * world.conjugate() * d * world).normalized();
        quats[t * 4] = static_cast<float>(local.x());
        quats[t * 4 + 1] = static_cast<float>(local.y());
        quats[t * 4 + 2] = static_cast<float>(local.z());
        quats[t * 4 + 3] = static_cast<float>(local.w());
      }
      samplers.push_back({{"input", input}, {"output", add_floats(quats, frames, "VEC4", false)}, {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", head_node_}, {"path", "rotation"}}}});
    }
    align();
    j["buffers"][0]["byteLength"] = bin.size();
    if (!j.contains("animations")) j["animations"] = Json::array();
    j["animations"].push_back({{"name", "think2sing"}, {"samplers", samplers}, {"channels", channels}});

    write_file_atomic(out, glb_container(j.dump(), bin));
  }

 private:
  void read() {
    const std::string b = read_binary_file(path_, kMaxAvatarBytes);
    if (b.size() < 20 || u32(b, 0) != kGlbMagic) fail("not a glTF binary (.glb or .vrm): no 'glTF' magic");
    if (u32(b, 4) != 2) fail(fmt::format("glTF binary version {}, not 2", u32(b, 4)));
    if (u32(b, 8) != b.size()) fail(fmt::format("its header claims {} bytes but the file has {}", u32(b, 8), b.size()));
    const std::uint64_t json_len = u32(b, 12);
    if (u32(b, 16) != kGlbJsonChunk) fail("its first chunk is not JSON");
    if (json_len > b.size() - 20) fail(fmt::format("its JSON chunk claims {} bytes; {} are left", json_len, b.size() - 20));
    try {
      glb_.json = Json::parse(b.begin() + 20, b.begin() + 20 + static_cast<std::ptrdiff_t>(json_len));
    } catch (const Json::exception& e) {
      fail(std::string("its JSON chunk is not JSON: ") + e.what());
    }
    if (!glb_.json.is_object()) fail("its JSON chunk is not an object");
    std::size_t at = 20 + static_cast<std::size_t>(json_len);
    at = (at + 3) / 4 * 4;
    if (at + 8 <= b.size()) {
      const std::uint64_t bin_len = u32(b, at);
      if (u32(b, at + 4) != kGlbBinChunk) fail("its second chunk is not BIN");
      if (bin_len > b.size() - at - 8) fail(fmt::format("its BIN chunk claims {} bytes; {} are left", bin_len, b.size() - at - 8));
      glb_.bin = b.substr(at + 8, static_cast<std::size_t>(bin_len));
    }
    if (const std::string problem = gltf_problem(b); !problem.empty()) fail("glTF: " + problem);
    check_ranges();
    const Json& j = glb_.json;
    if (j.contains("buffers")) {
      for (std::size_t i = 0; i < j["buffers"].size(); ++i) {
        if (j["buffers"][i].contains("uri")) fail(fmt::format("buffer {} is outside the file (a uri): pack the avatar into one .glb", i));
      }
      if (j["buffers"].size() > 1) fail("it has more than the one buffer a .glb holds");
    }
  }

  // Every bufferView inside its buffer, the buffer inside the BIN chunk, every accessor inside its
  // bufferView (tinygltf parses the document but leaves byte ranges to the reader).
  void check_ranges() const {
    const Json& j = glb_.json;
    auto number = [&](const Json& obj, const char* key, std::uint64_t fallback, const std::string& what) {
      if (!obj.contains(key)) return fallback;
      if (!obj[key].is_number_unsigned() || obj[key].get<std::uint64_t>() > kMaxAvatarBytes) fail(fmt::format("{}: bad {}", what, key));
      return obj[key].get<std::uint64_t>();
    };
    std::vector<std::uint64_t> buffer_bytes;
    for (const Json& buf : j.value("buffers", Json::array())) {
      buffer_bytes.push_back(number(buf, "byteLength", 0, "a buffer"));
      if (!buf.contains("uri") && buffer_bytes.back() > glb_.bin.size()) {
        fail(fmt::format("its buffer claims {} bytes but the BIN chunk has {}", buffer_bytes.back(), glb_.bin.size()));
      }
    }
    std::vector<std::uint64_t> view_bytes;
    const Json views = j.value("bufferViews", Json::array());
    for (std::size_t i = 0; i < views.size(); ++i) {
      const std::string what = fmt::format("bufferView {}", i);
      const std::uint64_t buffer = number(views[i], "buffer", ~0ull, what), offset = number(views[i], "byteOffset", 0, what),
                          length = number(views[i], "byteLength", 0, what);
      if (buffer >= buffer_bytes.size()) fail(what + " names no buffer");
      if (offset + length > buffer_bytes[buffer]) {
        fail(fmt::format("{} ends at byte {}, past its buffer's {}", what, offset + length, buffer_bytes[buffer]));
      }
      view_bytes.push_back(length);
    }
    static const std::map<std::string, std::uint64_t> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                                     {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    static const std::map<std::uint64_t, std::uint64_t> kBytes = {{5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}, {5125, 4}, {5126, 4}};
    const Json accessors = j.value("accessors", Json::array());
    for (std::size_t i = 0; i < accessors.size(); ++i) {
      const Json& a = accessors[i];
      const std::string what = fmt::format("accessor {}", i);
      const auto type = kComponents.find(a.value("type", ""));
      const auto size = kBytes.find(number(a, "componentType", 0, what));
      if (type == kComponents.end() || size == kBytes.end()) fail(what + " has an unknown type");
      const std::uint64_t count = number(a, "count", 0, what), element = type->second * size->second;
      if (count == 0) fail(what + " has no elements");
      if (!a.contains("bufferView")) continue;  // all zeros (or sparse only)
      const std::uint64_t view = number(a, "bufferView", ~0ull, what);
      if (view >= view_bytes.size()) fail(what + " names no bufferView");
      const std::uint64_t stride = number(views[view], "byteStride", element, what);
      const std::uint64_t end = number(a, "byteOffset", 0, what) + stride * (count - 1) + element;
      if (end > view_bytes[view]) fail(fmt::format("{} ends at byte {} of a {}-byte bufferView", what, end, view_bytes[view]));
    }
  }

  const Json& at(const char* key, std::size_t i) const {
    const Json& j = glb_.json;
    if (!j.contains(key) || !j[key].is_array() || i >= j[key].size()) fail(fmt::format("{} {} does not exist", key, i));
    return j[key][i];
  }

  std::size_t accessor_count(const Json& index) const {
    if (!index.is_number_unsigned()) fail("an accessor index is not a number");
    const Json& a = at("accessors", index.get<std::size_t>());
    return a.value("count", std::size_t{0});
  }

  void bind(std::size_t mesh, std::size_t target, std::size_t channel, float factor) {
    if (!target_count_.count(mesh) || target >= target_count_[mesh]) {
      fail(fmt::format("an expression binds morph target {} of mesh {}, which has {}", target, mesh,
                       target_count_.count(mesh) ? target_count_[mesh] : 0));
    }
    bindings_[mesh][target].push_back({channel, factor});
  }

  void map_targets() {
    const Json& j = glb_.json;
    if (!j.contains("meshes")) return;
    for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
      const Json& mesh = j["meshes"][m];
      if (!mesh.contains("primitives")) continue;
      std::size_t targets = 0;
      for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
        const Json& prim = mesh["primitives"][p];
        if (!prim.contains("targets")) continue;
        if (p > 0 && prim["targets"].size() != targets) fail(fmt::format("mesh {}: its primitives have different numbers of morph targets", m));
        targets = prim["targets"].size();
        if (!prim.contains("attributes") || !prim["attributes"].contains("POSITION")) continue;
        const std::size_t n = accessor_count(prim["attributes"]["POSITION"]);
        for (std::size_t t = 0; t < targets; ++t) {
          for (const auto& [attr, acc] : prim["targets"][t].items()) {
            if (accessor_count(acc) != n) {
              fail(fmt::format("mesh {} primitive {}: morph target {} ({}) has {} elements, the mesh {} vertices", m, p, t, attr,
                               accessor_count(acc), n));
            }
          }
        }
      }
      if (targets == 0) continue;
      target_count_[m] = targets;
      const Json* names = nullptr;
      if (mesh.contains("extras") && mesh["extras"].contains("targetNames")) names = &mesh["extras"]["targetNames"];
      else if (mesh["primitives"][0].contains("extras") && mesh["primitives"][0]["extras"].contains("targetNames"))
        names = &mesh["primitives"][0]["extras"]["targetNames"];
      if (!names || !names->is_array()) continue;
      for (std::size_t t = 0; t < std::min(targets, names->size()); ++t) {
        if (!(*names)[t].is_string()) continue;
        std::string name = (*names)[t].get<std::string>();
        if (const auto dot = name.rfind('.'); dot != std::string::npos) name = name.substr(dot + 1);
        if (const auto c = arkit_channel(name)) bind(m, t, *c, 1.0f);
      }
    }
    // VRM expressions with ARKit names ("Perfect Sync"), where the targets themselves are unnamed.
    const Json ext = j.value("extensions", Json::object());
    if (ext.contains("VRM") && ext["VRM"].contains("blendShapeMaster")) {
      const Json groups = ext["VRM"]["blendShapeMaster"].value("blendShapeGroups", Json::array());
      for (const Json& g : groups) {
        const auto c = g.contains("name") && g["name"].is_string() ? arkit_channel(g["name"].get<std::string>()) : std::nullopt;
        if (!c) continue;
        for (const Json& b : g.value("binds", Json::array())) {
          if (!b.contains("mesh") || !b.contains("index") || !b["mesh"].is_number_unsigned() || !b["index"].is_number_unsigned()) continue;
          const std::size_t mesh = b["mesh"].get<std::size_t>(), target = b["index"].get<std::size_t>();
          if (bindings_.count(mesh) && bindings_[mesh].count(target)) continue;  // named already
          bind(mesh, target, *c, std::clamp(b.value("weight", 100.0f) / 100.0f, 0.0f, 1.0f));
        }
      }
    }
    if (ext.contains("VRMC_vrm") && ext["VRMC_vrm"].contains("expressions")) {
      const Json custom = ext["VRMC_vrm"]["expressions"].value("custom", Json::object());
      for (const auto& [name, e] : custom.items()) {
        const auto c = arkit_channel(name);
        if (!c) continue;
        for (const Json& b : e.value("morphTargetBinds", Json::array())) {
          if (!b.contains("node") || !b.contains("index") || !b["node"].is_number_unsigned() || !b["index"].is_number_unsigned()) continue;
          const Json& node = at("nodes", b["node"].get<std::size_t>());
          if (!node.contains("mesh")) fail(fmt::format("VRM expression '{}' binds node {}, which has no mesh", name, b["node"].get<std::size_t>()));
          const std::size_t mesh = node["mesh"].get<std::size_t>(), target = b["index"].get<std::size_t>();
          if (bindings_.count(mesh) && bindings_[mesh].count(target)) continue;
          bind(mesh, target, *c, std::clamp(b.value("weight", 1.0f), 0.0f, 1.0f));
        }
      }
    }
    if (bindings_.empty()) {
      fail("it has no morph target named after an ARKit blendshape (jawOpen, eyeBlinkLeft, mouthSmile_L, ...): nothing to "
           "drive. Export glb without --avatar, or add ARKit blendshapes to the avatar");
    }
  }

  std::string node_name(long n) const { return at("nodes", static_cast<std::size_t>(n)).value("name", fmt::format("node {}", n)); }

  void find_head() {
    const Json& j = glb_.json;
    const Json ext = j.value("extensions", Json::object());
    auto use = [&](const Json& node) {
      if (!node.is_number_unsigned()) fail("a VRM humanoid bone names no node");
      at("nodes", node.get<std::size_t>());
      head_node_ = node.get<long>();
    };
    if (ext.contains("VRMC_vrm") && ext["VRMC_vrm"].contains("humanoid")) {
      const Json bones = ext["VRMC_vrm"]["humanoid"].value("humanBones", Json::object());
      for (const char* bone : {"head", "neck"}) {
        if (head_node_ < 0 && bones.contains(bone) && bones[bone].contains("node")) use(bones[bone]["node"]);
      }
    }
    if (head_node_ < 0 && ext.contains("VRM") && ext["VRM"].contains("humanoid")) {
      faces_minus_z_ = true;
      for (const char* bone : {"head", "neck"}) {
        const Json bones = ext["VRM"]["humanoid"].value("humanBones", Json::array());
        for (const Json& b : bones) {
          if (head_node_ < 0 && b.value("bone", "") == bone && b.contains("node")) use(b["node"]);
        }
      }
    }
    const std::size_t nodes = j.contains("nodes") ? j["nodes"].size() : 0;
    for (const char* wanted : {"head", "neck"}) {
      for (std::size_t n = 0; n < nodes && head_node_ < 0; ++n) {
        std::string name = j["nodes"][n].value("name", "");
        if (const auto colon = name.rfind(':'); colon != std::string::npos) name = name.substr(colon + 1);  // mixamorig:Head
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
        if (name == wanted) head_node_ = static_cast<long>(n);
      }
    }
    if (head_node_ >= 0 && at("nodes", static_cast<std::size_t>(head_node_)).contains("matrix")) {
      log_warn("{}: the head node '{}' is placed by a matrix, which glTF does not animate; the head will not turn", path_,
               node_name(head_node_));
      head_node_ = -1;
    }
    parents_.assign(nodes, -1);
    for (std::size_t n = 0; n < nodes; ++n) {
      for (const Json& c : j["nodes"][n].value("children", Json::array())) {
        if (c.is_number_unsigned() && c.get<std::size_t>() < nodes) parents_[c.get<std::size_t>()] = static_cast<long>(n);
      }
    }
  }

  Eigen::Quaterniond local_rotation(long n) const {
    const Json& node = at("nodes", static_cast<std::size_t>(n));
    if (node.contains("matrix") && node["matrix"].size() == 16) {
      Eigen::Matrix3d r;
      for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row) r(row, c) = node["matrix"][c * 4 + row].get<double>();
        r.col(c).normalize();
      }
      return Eigen::Quaterniond(r).normalized();
    }
    if (!node.contains("rotation") || node["rotation"].size() != 4) return Eigen::Quaterniond::Identity();
    const Json& q = node["rotation"];
    return Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()).normalized();
  }

  Eigen::Quaterniond world_rotation(long n) const {
    Eigen::Quaterniond w = Eigen::Quaterniond::Identity();
    for (long k = n, guard = 0; k >= 0 && guard < static_cast<long>(parents_.size()) + 1; k = parents_[static_cast<std::size_t>(k)], ++guard) {
      w = local_rotation(k) * w;
    }
    return w;
  }

  static Eigen::Quaterniond quaternion(const std::array<float, 3>& a) {
    const Eigen::Vector3d v(a[0], a[1], a[2]);
    const double angle = v.norm();
    return angle < 1e-12 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
  }

  std::string path_;
  Glb glb_;
  std::map<std::size_t, std::size_t> target_count_;                            // mesh -> targets
  std::map<std::size_t, std::map<std::size_t, std::vector<Binding>>> bindings_;  // mesh -> target -> channels
  long head_node_ = -1;
  bool faces_minus_z_ = false;
  std::vector<long> parents_;
};

}  // namespace

std::vector<std::string> AvatarReport::found_names() const {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < kArkitChannels; ++c) {
    if (found[c]) out.emplace_back(arkit_channel_names()[c]);
  }
  return out;
}

std::vector<std::string> AvatarReport::missing_names() const {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < kArkitChannels; ++c) {
    if (!found[c]) out.emplace_back(arkit_channel_names()[c]);
  }
  return out;
}

std::string avatar_summary(const AvatarReport& r, const fs::path& avatar) {
  const auto missing = r.missing_names();
  std::string line = fmt::format("{}: {} of {} ARKit channels on {} morph targets", avatar.filename().string(),
                                 kArkitChannels - missing.size(), kArkitChannels, r.targets_driven);
  if (!missing.empty()) line += fmt::format(" (missing, left still: {})", fmt::join(missing, ", "));
  line += r.head_node.empty() ? "; no head or neck bone found: the head does not turn"
                              : fmt::format("; head turned by bone '{}'", r.head_node);
  return line;
}

struct AvatarFile::Impl {
  Avatar avatar;
};

AvatarFile::AvatarFile(const fs::path& avatar) : impl_(std::make_unique<Impl>(Impl{Avatar(avatar)})) {}
AvatarFile::~AvatarFile() = default;
AvatarFile::AvatarFile(AvatarFile&&) noexcept = default;
AvatarFile& AvatarFile::operator=(AvatarFile&&) noexcept = default;

AvatarReport AvatarFile::report() const { return impl_->avatar.report(); }

AvatarReport AvatarFile::write_driven(const fs::path& out, const MotionSequence& motion, const HeadModel& made_for) && {
  AvatarReport r = impl_->avatar.report();
  impl_->avatar.write(out, motion, made_for);
  r.frames = motion.frames();
  return r;
}

AvatarReport inspect_avatar(const fs::path& avatar) { return AvatarFile(avatar).report(); }

AvatarReport write_driven_avatar(const fs::path& avatar, const fs::path& out, const MotionSequence& motion,
                                 const HeadModel& made_for) {
  return AvatarFile(avatar).write_driven(out, motion, made_for);
}

}  // namespace t2s
