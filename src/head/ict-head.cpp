#include "think2sing/head/ict-head.h"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "think2sing/core/data-path.h"
#include "think2sing/core/error.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/io/json-integer.h"
#include "think2sing/io/text-file.h"
#include "preview-mesh.h"
#include "rig-geometry.h"

namespace t2s {
namespace {

using Json = nlohmann::json;
constexpr char kMagic[8] = {'T', '2', 'S', 'H', 'E', 'A', 'D', '1'};
constexpr std::uint64_t kMaxFileBytes = 256ull << 20;
constexpr std::size_t kMaxVertices = 1u << 20;
constexpr std::string_view kPartNames[kNumHeadParts] = {"skin",  "lips",   "mouth_socket", "gums_tongue", "teeth",
                                                         "sclera", "iris", "pupil",        "lashes",      "eye_socket"};
// t2s-head-v1's root and neck joints (rig-geometry.h); the ICT head is placed so that its eyes sit
// on that head's eye joints, and the ICT jaw's pivot (fitted to jawOpen's lower teeth) lies 9 mm
// from that head's jaw joint (builtin-head-skinning.cpp).
using rig::kNeckJoint;
using rig::kRootJoint;
const Eigen::Vector3d kJawJoint(0.0, -0.0147, -0.0095);

// Linear-RGB albedo of each part.
constexpr float kAlbedo[kNumHeadParts][3] = {
    {0.66f, 0.44f, 0.34f},  // skin
    {0.58f, 0.27f, 0.25f},  // lips
    {0.28f, 0.08f, 0.08f},  // mouth socket
    {0.46f, 0.13f, 0.13f},  // gums and tongue
    {0.86f, 0.83f, 0.74f},  // teeth
    {0.88f, 0.86f, 0.82f},  // sclera
    {0.21f, 0.12f, 0.055f},  // iris
    {0.015f, 0.012f, 0.01f},  // pupil
    {0.09f, 0.06f, 0.045f},  // lashes
    {0.42f, 0.18f, 0.16f},  // eye socket (the pink inside of the lids)
};

using rig::smoothstep;

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path.string()) {
    bytes_ = read_binary_file(path, kMaxFileBytes);
    const std::uint64_t size = bytes_.size();
    if (size < 12 || std::memcmp(bytes_.data(), kMagic, 8) != 0) fail("not a think2sing head file (no T2SHEAD1 magic)");
    std::uint32_t n;
    std::memcpy(&n, bytes_.data() + 8, 4);
    if (n > size - 12) fail(fmt::format("its header claims {} bytes but the file has {}", n, size - 12));
    try {
      header_ = Json::parse(bytes_.begin() + 12, bytes_.begin() + 12 + n);
    } catch (const Json::exception& e) {
      fail(std::string("its header is not JSON: ") + e.what());
    }
    if (!header_.is_object()) fail("its header is not a JSON object");
    data_begin_ = 12 + n;
    if (!header_.contains("arrays") || !header_["arrays"].is_array()) fail("its header has no \"arrays\" list");
    for (const Json& a : header_["arrays"]) {
      if (!a.is_object() || !a.contains("name") || !a["name"].is_string()) fail("an array entry has no name");
      index_[a["name"].get<std::string>()] = &a;
    }
  }

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(path_, problem); }
  const Json& header() const { return header_; }

  std::size_t integer(const Json& obj, const char* key, std::size_t max) const {
    const auto v = obj.contains(key) ? json_integer<std::uint64_t>(obj[key]) : std::nullopt;
    if (!v || *v > max) fail(fmt::format("\"{}\" must be an integer from 0 to {}", key, max));
    return static_cast<std::size_t>(*v);
  }

  // The array `name` with dtype `dtype` and shape `shape` (0 = any extent; the extents found go
  // back in `shape`), as raw little-endian bytes.
  const char* array(const std::string& name, const char* dtype, std::size_t item, std::vector<std::size_t>& shape) const {
    const auto it = index_.find(name);
    if (it == index_.end()) fail("no array \"" + name + "\"");
    const Json& a = *it->second;
    if (!a.contains("dtype") || a["dtype"] != dtype) fail(fmt::format("array \"{}\" must be {}", name, dtype));
    if (!a.contains("shape") || !a["shape"].is_array() || a["shape"].size() != shape.size()) {
      fail(fmt::format("array \"{}\" must have {} dimensions", name, shape.size()));
    }
    std::uint64_t count = 1;
    for (std::size_t d = 0; d < shape.size(); ++d) {
      const auto extent = json_integer<std::uint64_t>(a["shape"][d]);
      if (!extent || *extent > kMaxFileBytes || (shape[d] && *extent != shape[d])) {
        fail(fmt::format("array \"{}\" has the wrong shape", name));
      }
      shape[d] = static_cast<std::size_t>(*extent);
      count *= *extent;
      if (count > kMaxFileBytes) fail(fmt::format("array \"{}\" is too large", name));
    }
    const std::size_t offset = integer(a, "offset", kMaxFileBytes);
    const std::size_t bytes = integer(a, "bytes", kMaxFileBytes);
    if (bytes != count * item) fail(fmt::format("array \"{}\" claims {} bytes for {} items", name, bytes, count));
    if (data_begin_ + offset + bytes > bytes_.size()) fail(fmt::format("array \"{}\" runs past the end of the file", name));
    return bytes_.data() + data_begin_ + offset;
  }

 private:
  std::string path_;
  std::string bytes_;
  Json header_;
  std::size_t data_begin_ = 0;
  std::map<std::string, const Json*> index_;
};

template <typename T>
T load(const char* p, std::size_t i) {
  T x;
  std::memcpy(&x, p + i * sizeof(T), sizeof(T));
  return x;
}

Eigen::Vector3d vertex(const LinearHeadModelData& d, std::size_t i) {
  return {d.v_template[i * 3], d.v_template[i * 3 + 1], d.v_template[i * 3 + 2]};
}

// Regressor row putting `target` at a fixed affine combination of four vertices no expression moves.
void regress(const LinearHeadModelData& d, const std::array<std::size_t, 4>& ids, const Eigen::Vector3d& target,
             float* row) {
  std::array<Eigen::Vector3d, 4> points;
  for (std::size_t k = 0; k < 4; ++k) points[k] = vertex(d, ids[k]);
  rig::regress_joint(points, ids, target, row);
}

void make_skinning(LinearHeadModelData& d, const std::vector<HeadPart>& parts, const std::vector<char>& moved) {
  const std::size_t v = d.num_vertices;
  d.weights.assign(v * kNumJoints, 0.0f);
  std::array<std::vector<std::size_t>, 2> eye_ids;
  for (std::size_t i = 0; i < v; ++i) {
    float* w = d.weights.data() + i * kNumJoints;
    const HeadPart p = parts[i];
    if (p == HeadPart::kSclera || p == HeadPart::kIris || p == HeadPart::kPupil) {
      const int eye = d.v_template[i * 3] > 0.0f ? 0 : 1;  // 0: eye_left (+x), 1: eye_right
      w[3 + eye] = 1.0f;
      eye_ids[static_cast<std::size_t>(eye)].push_back(i);
      continue;
    }
    const double head = smoothstep(-0.180, -0.115, d.v_template[i * 3 + 1]);
    w[0] = static_cast<float>(1.0 - head);
    w[1] = static_cast<float>(head);
  }
  // Frame vertices: the top and bottom of the skin no expression moves, and a left/right pair
  // behind the ears.
  std::size_t top = 0, bottom = 0, side = 0;
  bool any = false;
  for (std::size_t i = 0; i < v; ++i) {
    if (moved[i] || parts[i] != HeadPart::kSkin) continue;
    const Eigen::Vector3d p = vertex(d, i);
    if (!any) top = bottom = side = i, any = true;
    if (p.y() > vertex(d, top).y()) top = i;
    if (p.y() < vertex(d, bottom).y()) bottom = i;
    const Eigen::Vector3d s = vertex(d, side);
    if (p.x() > 0.03 && p.z() < -0.02 && std::abs(p.y()) + std::abs(p.x() - 0.07) < std::abs(s.y()) + std::abs(s.x() - 0.07)) side = i;
  }
  const Eigen::Vector3d s = vertex(d, side);
  std::size_t other = side;
  double best = 1e9;
  for (std::size_t i = 0; i < v; ++i) {
    if (moved[i] || parts[i] != HeadPart::kSkin) continue;
    const double dist = (vertex(d, i) - Eigen::Vector3d(-s.x(), s.y(), s.z())).norm();
    if (dist < best) best = dist, other = i;
  }
  if (!any || side == other) throw InternalError("ICT head: no fixed vertices for the joint regressor");
  d.j_regressor.assign(kNumJoints * v, 0.0f);
  const std::array<std::size_t, 4> frame{top, bottom, side, other};
  regress(d, frame, kRootJoint, d.j_regressor.data());
  regress(d, frame, kNeckJoint, d.j_regressor.data() + v);
  regress(d, frame, kJawJoint, d.j_regressor.data() + 2 * v);
  // Eyes: the mean of each eyeball's vertices.
  for (std::size_t e = 0; e < 2; ++e) {
    if (eye_ids[e].empty()) throw InternalError("ICT head: an eye has no eyeball vertices");
    float* row = d.j_regressor.data() + (3 + e) * v;
    for (std::size_t i : eye_ids[e]) row[i] = 1.0f / static_cast<float>(eye_ids[e].size());
  }
}

// Region masks, from the landmarks: approximations good for display heads (the metrics measure on
// t2s-head-v1).
void make_regions(LinearHeadModelData& d, const std::vector<HeadPart>& parts, const std::vector<std::size_t>& lm) {
  auto at = [&](int k) { return vertex(d, lm[static_cast<std::size_t>(k)]); };
  auto mean = [&](int a, int b) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int k = a; k < b; ++k) m += at(k);
    return Eigen::Vector3d(m / (b - a));
  };
  auto near = [&](const Eigen::Vector3d& p, int a, int b, double r) {
    for (int k = a; k < b; ++k) {
      if ((at(k) - p).norm() < r) return true;
    }
    return false;
  };
  namespace L = landmarks;
  const Eigen::Vector3d eye_r = mean(36, 42), eye_l = mean(42, 48), mouth = mean(L::kMouthBegin, L::kMouthEnd);
  double brow_top = -1.0;
  for (int k = L::kBrowsBegin; k < L::kBrowsEnd; ++k) brow_top = std::max(brow_top, at(k).y());
  const double chin = at(8).y();
  auto put = [&](HeadRegion r, std::size_t i) { d.regions[static_cast<std::size_t>(r)].push_back(static_cast<int>(i)); };
  for (std::size_t i = 0; i < d.num_vertices; ++i) {
    const Eigen::Vector3d p = vertex(d, i);
    const HeadPart part = parts[i];
    if (part == HeadPart::kLips) put(HeadRegion::kLips, i);
    if (part != HeadPart::kSkin && part != HeadPart::kLips) continue;
    const bool front = p.z() > eye_r.z() - 0.035;
    if (front && p.y() > chin - 0.01 && std::abs(p.x()) < 0.075) put(HeadRegion::kFace, i);
    if (front && p.y() > brow_top + 0.005 && std::abs(p.x()) < 0.06) put(HeadRegion::kForehead, i);
    if ((p - eye_r).norm() < 0.025 || (p - eye_l).norm() < 0.025) put(HeadRegion::kEyeRegion, i);
    if (front && near(p, L::kBrowsBegin, L::kBrowsEnd, 0.01)) put(HeadRegion::kEyebrows, i);
    if (front && (p - mouth).norm() < 0.035) put(HeadRegion::kMouth, i);
    if (front && near(p, L::kNoseBegin, L::kNoseEnd, 0.012)) put(HeadRegion::kNose, i);
    if (p.y() < chin - 0.005) put(HeadRegion::kNeck, i);
  }
}

// The scan has no eyebrows (its albedo is one skin tone), so brow motion would show only as a
// faint fold of the forehead: each brow is painted on the skin as a band along its five iBUG
// landmarks (17-21, 22-26), its upper edge kBrowAbove over their line, thicker medially, fading at
// both ends (the width and place chosen by looking at renders, docs/head-ict/). In [0, 1]: how much
// of vertex `p` is brow hair.
constexpr double kBrowAbove = 0.005;  // the hair's upper edge above the landmarks' line, metres
double eyebrow_weight(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& brow_line) {
  // brow_line: the subject's left brow (+x), medial to lateral; the right brow is its mirror
  const double ax = std::abs(p.x());
  const double inner = brow_line.front().x(), outer = brow_line.back().x();
  if (p.z() < brow_line.back().z() - 0.01 || ax < inner - 0.004 || ax > outer + 0.004) return 0.0;
  std::size_t k = 1;
  while (k + 1 < brow_line.size() && brow_line[k].x() < ax) ++k;
  const Eigen::Vector3d &a = brow_line[k - 1], &b = brow_line[k];
  const double t = std::clamp((ax - a.x()) / (b.x() - a.x()), 0.0, 1.0);
  const double top = a.y() + t * (b.y() - a.y());
  const double along = std::clamp((ax - inner) / (outer - inner), 0.0, 1.0);
  const double height = 0.0085 - 0.0045 * smoothstep(0.1, 1.0, along);  // 8.5 mm medially, 4 mm at the tail
  const double below = top + kBrowAbove - p.y();  // from the brow's upper edge down
  const double band = smoothstep(-0.0008, 0.0006, below) * (1.0 - smoothstep(height - 0.0015, height + 0.0005, below));
  return band * smoothstep(inner - 0.004, inner + 0.002, ax) * (1.0 - smoothstep(outer - 0.004, outer + 0.003, ax));
}

// The parts inside the mouth: darkened with depth (make_colors) and lit through the lips' opening
// by the renderer (HeadModel::mouth_inside()).
bool inside_mouth(HeadPart p) { return p == HeadPart::kMouthSocket || p == HeadPart::kGumsTongue || p == HeadPart::kTeeth; }

void make_colors(LinearHeadModelData& d, const std::vector<HeadPart>& parts, const std::vector<std::size_t>& lm) {
  constexpr float kBrowHair[3] = {0.075f, 0.05f, 0.038f};
  std::vector<Eigen::Vector3d> brow_line;  // landmarks 22-26: the left brow, medial to lateral
  for (int k = 22; k <= 26; ++k) brow_line.push_back(vertex(d, lm[static_cast<std::size_t>(k)]));
  // The mouth's inside darkens with depth, over 4 cm behind the front teeth (a stand-in for the
  // occlusion a rasterizer without shadows cannot give).
  double front = -1e9;
  for (std::size_t i = 0; i < d.num_vertices; ++i) {
    if (!inside_mouth(parts[i])) continue;
    front = std::max(front, double(d.v_template[i * 3 + 2]));
  }
  d.vertex_colors.resize(d.num_vertices * 3);
  for (std::size_t i = 0; i < d.num_vertices; ++i) {
    const HeadPart p = parts[i];
    double shade = 1.0;
    if (inside_mouth(p)) {
      const double floor = p == HeadPart::kTeeth ? 0.5 : 0.15;  // enamel stays light
      shade = floor + (1.0 - floor) * smoothstep(front - 0.04, front, d.v_template[i * 3 + 2]);
    }
    const double brow = p == HeadPart::kSkin ? 0.92 * eyebrow_weight(vertex(d, i), brow_line) : 0.0;
    for (int k = 0; k < 3; ++k) {
      const double albedo = (1.0 - brow) * kAlbedo[static_cast<std::size_t>(p)][k] + brow * kBrowHair[k];
      d.vertex_colors[i * 3 + k] = static_cast<float>(albedo * shade);
    }
  }
}

// The preview's lighter faces (preview-mesh.h): the skin where no expression moves it by more than
// 2 mm (scalp, neck, the back of the head) to a quarter, the skin that moves to half, the painted
// brows as they are (their band is vertex colour, which a collapse would smear), the lashes as they
// are (thin strips), the mouth's inside and the eyes' discs to a third. Shares chosen by looking at
// the preview beside the full mesh (docs/RENDER.md).
void make_preview_faces(LinearHeadModelData& d, const std::vector<HeadPart>& parts) {
  constexpr float kMovingM = 0.002f;
  enum Group { kStillSkin, kMovingSkin, kBrows, kFirstPart };
  std::vector<float> keep = {0.25f, 0.5f, 1.0f};
  for (std::size_t p = 0; p < kNumHeadParts; ++p) {
    const auto part = static_cast<HeadPart>(p);
    keep.push_back(part == HeadPart::kLashes ? 1.0f : part == HeadPart::kLips || part == HeadPart::kSclera ? 0.5f : 1.0f / 3.0f);
  }
  const std::size_t e = d.num_expression;
  std::vector<char> moving(d.num_vertices, 0), brow(d.num_vertices, 0);
  for (std::size_t i = 0; i < d.num_vertices; ++i) {
    for (std::size_t k = 0; k < e && !moving[i]; ++k) {
      double sq = 0.0;
      for (std::size_t c = 0; c < 3; ++c) sq += std::pow(d.exprdirs[(i * 3 + c) * e + k], 2);
      moving[i] = sq > kMovingM * kMovingM;
    }
    for (int c = 0; c < 3; ++c) {
      brow[i] = brow[i] || std::abs(d.vertex_colors[i * 3 + c] - kAlbedo[static_cast<std::size_t>(HeadPart::kSkin)][c]) > 1e-4f;
    }
  }
  std::vector<int> group(d.faces.size());
  for (std::size_t f = 0; f < d.faces.size(); ++f) {
    const auto& t = d.faces[f];
    const auto first = static_cast<std::size_t>(t[0]);
    if (parts[first] != HeadPart::kSkin) {
      group[f] = kFirstPart + static_cast<int>(parts[first]);
      continue;
    }
    bool any_brow = false, any_moving = false;
    for (int i : t) any_brow = any_brow || brow[static_cast<std::size_t>(i)], any_moving = any_moving || moving[static_cast<std::size_t>(i)];
    group[f] = any_brow ? kBrows : any_moving ? kMovingSkin : kStillSkin;
  }
  d.preview_faces = simplify_for_preview(d, group, keep, 0.0005f);
}

}  // namespace

HeadFile read_head_file(const std::filesystem::path& path) {
  const Reader r(path);
  const Json& h = r.header();
  if (!h.contains("format") || h["format"] != "t2s-head") r.fail("its header's \"format\" is not \"t2s-head\"");
  if (r.integer(h, "version", 1000) != 1) r.fail("only version 1 of the head file is known");
  if (!h.contains("id") || !h["id"].is_string() || h["id"].get<std::string>().empty()) r.fail("its header has no \"id\"");
  HeadFile out;
  LinearHeadModelData& d = out.data;
  d.id = h["id"].get<std::string>();
  const std::size_t v = r.integer(h, "num_vertices", kMaxVertices);
  if (v == 0) r.fail("it has no vertices");
  d.num_vertices = v;

  std::vector<std::size_t> shape{v, 3};
  const char* pos = r.array("positions", "float32", 4, shape);
  d.v_template.resize(v * 3);
  for (std::size_t i = 0; i < v * 3; ++i) {
    d.v_template[i] = load<float>(pos, i);
    if (!std::isfinite(d.v_template[i]) || std::abs(d.v_template[i]) > 10.0f) r.fail("a vertex position is not finite");
  }
  shape = {0, 3};
  const char* tri = r.array("faces", "uint32", 4, shape);
  d.faces.resize(shape[0]);
  for (std::size_t f = 0; f < shape[0]; ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t idx = load<std::uint32_t>(tri, f * 3 + k);
      if (idx >= v) r.fail(fmt::format("face {} names vertex {} of {}", f, idx, v));
      d.faces[f][k] = static_cast<int>(idx);
    }
  }
  shape = {v};
  const char* part = r.array("parts", "uint8", 1, shape);
  out.parts.resize(v);
  for (std::size_t i = 0; i < v; ++i) {
    const auto p = static_cast<std::uint8_t>(part[i]);
    if (p >= kNumHeadParts) r.fail(fmt::format("vertex {} has part {}, not one of the {} parts", i, p, kNumHeadParts));
    out.parts[i] = static_cast<HeadPart>(p);
  }
  if (!h.contains("parts") || !h["parts"].is_array() || h["parts"].size() != kNumHeadParts) r.fail("its \"parts\" list is not the 10 parts");
  for (std::size_t k = 0; k < kNumHeadParts; ++k) {
    if (h["parts"][k] != kPartNames[k]) r.fail(fmt::format("part {} must be \"{}\"", k, kPartNames[k]));
  }

  if (!h.contains("landmarks") || !h["landmarks"].is_array() || h["landmarks"].size() != kNumLandmarks) {
    r.fail("its header must list 68 landmark vertices");
  }
  std::vector<std::size_t> lm(kNumLandmarks);
  for (std::size_t k = 0; k < kNumLandmarks; ++k) {
    const auto idx = json_integer<std::uint64_t>(h["landmarks"][k]);
    if (!idx || *idx >= v) r.fail(fmt::format("landmark {} is not a vertex", k));
    lm[k] = static_cast<std::size_t>(*idx);
  }
  // Each landmark on a face that uses its vertex, all the weight on that corner.
  std::vector<int> face_of(v, -1);
  for (std::size_t f = 0; f < d.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (face_of[static_cast<std::size_t>(d.faces[f][k])] < 0) face_of[static_cast<std::size_t>(d.faces[f][k])] = static_cast<int>(f);
    }
  }
  for (std::size_t k = 0; k < kNumLandmarks; ++k) {
    const int f = face_of[lm[k]];
    if (f < 0) r.fail(fmt::format("landmark {} lies on no face", k));
    d.landmarks.face[k] = f;
    for (int c = 0; c < 3; ++c) {
      d.landmarks.barycentric[k][static_cast<std::size_t>(c)] = d.faces[static_cast<std::size_t>(f)][c] == static_cast<int>(lm[k]) ? 1.0f : 0.0f;
    }
  }

  // Expressions, in ARKit's order; names that are no ARKit channel after them.
  if (!h.contains("expressions") || !h["expressions"].is_array() || h["expressions"].empty() ||
      h["expressions"].size() > 256) {
    r.fail("its header must list 1 to 256 expressions");
  }
  std::vector<std::pair<std::size_t, const Json*>> order;
  for (const Json& e : h["expressions"]) {
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string()) r.fail("an expression has no name");
    const auto c = arkit_channel(e["name"].get<std::string>());
    order.emplace_back(c ? *c : kArkitChannels + order.size(), &e);
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  d.num_expression = order.size();
  d.exprdirs.assign(v * 3 * d.num_expression, 0.0f);
  std::vector<char> moved(v, 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Json& e = *order[k].second;
    const std::string name = e["name"].get<std::string>();
    if (std::find(d.expression_names.begin(), d.expression_names.end(), name) != d.expression_names.end()) {
      r.fail("expression \"" + name + "\" is listed twice");
    }
    d.expression_names.push_back(name);
    if (!e.contains("scale") || !e["scale"].is_number() || !std::isfinite(e["scale"].get<double>()) ||
        !(e["scale"].get<double>() > 0.0) || e["scale"].get<double>() > 1.0) {
      r.fail("expression \"" + name + "\" needs a scale in (0, 1]");
    }
    const float scale = e["scale"].get<float>();
    std::vector<std::size_t> ishape{0};
    const char* idx = r.array(name + ".indices", "uint32", 4, ishape);
    std::vector<std::size_t> dshape{ishape[0], 3};
    const char* del = r.array(name + ".deltas", "int16", 2, dshape);
    for (std::size_t j = 0; j < ishape[0]; ++j) {
      const std::uint32_t i = load<std::uint32_t>(idx, j);
      if (i >= v) r.fail(fmt::format("expression \"{}\" moves vertex {} of {}", name, i, v));
      moved[i] = 1;
      for (std::size_t c = 0; c < 3; ++c) {
        d.exprdirs[(i * 3 + c) * d.num_expression + k] = scale * static_cast<float>(load<std::int16_t>(del, j * 3 + c));
      }
    }
  }
  make_skinning(d, out.parts, moved);
  make_regions(d, out.parts, lm);
  make_colors(d, out.parts, lm);
  make_preview_faces(d, out.parts);
  for (std::size_t i = 0; i < v; ++i) {
    if (inside_mouth(out.parts[i])) d.mouth_inside.push_back(static_cast<int>(i));
  }
  return out;
}

namespace {
struct IctHead {
  std::shared_ptr<const LinearHeadModel> head;
  std::vector<HeadPart> parts;
  std::string error;
};

const IctHead& ict_head() {
  static const IctHead state = [] {
    IctHead s;
    const auto path = find_data_file("THINK2SING_HEADS", "heads", "assets/heads", std::string(kIctHeadFile));
    if (!path) {
      s.error = "the ICT head is not installed; looked for " + std::string(kIctHeadFile) + " in:";
      for (const auto& dir : data_search_path("THINK2SING_HEADS", "heads", "assets/heads")) s.error += "\n  " + dir.string();
      s.error += "\n(pass --head t2s-head-v1, or rebuild it with scripts/convert-ict-facekit.py: docs/HEAD.md)";
      return s;
    }
    HeadFile file = read_head_file(*path);
    s.parts = std::move(file.parts);
    s.head = std::make_shared<const LinearHeadModel>(std::move(file.data));
    return s;
  }();
  if (!state.head) throw UserError(state.error);
  return state;
}
}  // namespace

std::shared_ptr<const LinearHeadModel> make_ict_head() { return ict_head().head; }

const std::vector<HeadPart>& ict_head_parts() { return ict_head().parts; }

}  // namespace t2s
