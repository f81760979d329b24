#include "think2sing/head/flame-loader.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "think2sing/core/error.h"
#include "think2sing/io/npz.h"

namespace t2s {
namespace {

std::string shape_string(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

class FlameFile {
 public:
  explicit FlameFile(const std::filesystem::path& path) : src_(path.string()), arrays_(read_npz(path)) {}

  bool has(const std::string& key) const { return arrays_.count(key) > 0; }

  const NpyArray& get(const std::string& key) const {
    auto it = arrays_.find(key);
    if (it == arrays_.end()) fail(key, "missing key (see docs/HEAD.md for the FLAME .npz layout)");
    if (it->second.kind == NpyKind::kUnicode || it->second.kind == NpyKind::kBytes) fail(key, "must be numeric");
    return it->second;
  }

  // The array with exactly `shape` (0 = any extent), converted to float.
  std::vector<float> floats(const std::string& key, const std::vector<std::size_t>& shape) const {
    const NpyArray& a = get(key);
    check_shape(key, a, shape);
    return a.to_float(src_ + ":" + key);
  }

  std::vector<long long> ints(const std::string& key, const std::vector<std::size_t>& shape) const {
    const NpyArray& a = get(key);
    check_shape(key, a, shape);
    std::vector<long long> out;
    for (double x : a.to_double(src_ + ":" + key)) {
      if (!std::isfinite(x) || x != std::floor(x)) fail(key, "must hold integers");
      out.push_back(static_cast<long long>(x));
    }
    return out;
  }

  void check_shape(const std::string& key, const NpyArray& a, const std::vector<std::size_t>& shape) const {
    bool ok = a.shape.size() == shape.size();
    for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] == 0 || a.shape[i] == shape[i];
    if (!ok) {
      std::string want = "(";
      for (std::size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + (shape[i] ? std::to_string(shape[i]) : std::string("*"));
      fail(key, "has shape " + shape_string(a.shape) + ", expected " + want + ")");
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(src_, "key '" + key + "' " + problem);
  }

  const NpyArray& raw(const std::string& key) const { return arrays_.at(key); }
  const std::string& source() const { return src_; }

 private:
  std::string src_;
  std::map<std::string, NpyArray> arrays_;
};

// [V, 3, K] -> columns [k0, k0 + n) as [V, 3, n].
std::vector<float> take_columns(const std::vector<float>& dirs, std::size_t v, std::size_t k, std::size_t k0, std::size_t n) {
  std::vector<float> out(v * 3 * n);
  for (std::size_t r = 0; r < v * 3; ++r) std::copy_n(dirs.data() + r * k + k0, n, out.data() + r * n);
  return out;
}

// Regions FLAME_masks.pkl lacks (eyebrows, mouth) or a conversion left out are derived from the
// landmarks on the template: vertices within a radius of a landmark group, the radius a fraction of
// the outer-eye-corner distance (~9 cm on FLAME). See docs/HEAD.md.
std::vector<int> derive_region(HeadRegion r, const std::vector<float>& verts, const std::vector<float>& lmk) {
  auto p = [&](int l, int c) { return lmk[static_cast<std::size_t>(l) * 3 + c]; };
  const float io = std::hypot(p(36, 0) - p(45, 0), p(36, 1) - p(45, 1), p(36, 2) - p(45, 2));
  std::vector<int> group;
  float radius = 0.0f;
  auto range = [&](int b, int e) {
    for (int l = b; l < e; ++l) group.push_back(l);
  };
  switch (r) {
    case HeadRegion::kLips: range(48, 68); radius = 0.06f; break;
    case HeadRegion::kMouth: range(48, 68); range(31, 36); range(6, 11); radius = 0.2f; break;
    case HeadRegion::kNose: range(27, 36); radius = 0.12f; break;
    case HeadRegion::kEyebrows: range(17, 27); radius = 0.08f; break;
    case HeadRegion::kEyeRegion: range(36, 48); radius = 0.2f; break;
    case HeadRegion::kFace: range(0, 68); radius = 0.25f; break;
    case HeadRegion::kForehead: range(17, 27); radius = 0.45f; break;
    case HeadRegion::kNeck: break;
  }
  const std::size_t n = verts.size() / 3;
  std::vector<int> out;
  float brow_top = -1e9f, chin = p(8, 1);
  for (int l = 17; l < 27; ++l) brow_top = std::max(brow_top, p(l, 1));
  for (std::size_t i = 0; i < n; ++i) {
    const float x = verts[i * 3], y = verts[i * 3 + 1], z = verts[i * 3 + 2];
    bool in = false;
    if (r == HeadRegion::kNeck) {
      in = y < chin - 0.15f * io;
    } else {
      for (int l : group) {
        if (std::hypot(x - p(l, 0), y - p(l, 1), z - p(l, 2)) < radius * io) {
          in = true;
          break;
        }
      }
      if (r == HeadRegion::kForehead) in = in && y > brow_top + 0.05f * io;
    }
    if (in) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace

std::shared_ptr<const LinearHeadModel> load_flame_model(const std::filesystem::path& path) {
  FlameFile file(path);
  LinearHeadModelData d;
  d.id = "flame:" + path.string();

  const NpyArray& tmpl = file.get("v_template");
  file.check_shape("v_template", tmpl, {0, 3});
  const std::size_t v = tmpl.shape[0];
  if (v == 0) file.fail("v_template", "has no vertices");
  d.num_vertices = v;
  d.v_template = file.floats("v_template", {v, 3});

  const NpyArray& sd = file.get("shapedirs");
  file.check_shape("shapedirs", sd, {v, 3, 0});
  const std::size_t k = sd.shape[2];
  const std::vector<float> shapedirs = file.floats("shapedirs", {v, 3, k});
  if (file.has("exprdirs")) {
    const NpyArray& ed = file.get("exprdirs");
    file.check_shape("exprdirs", ed, {v, 3, 0});
    d.num_shape = k;
    d.shapedirs = shapedirs;
    d.num_expression = ed.shape[2];
    d.exprdirs = file.floats("exprdirs", {v, 3, d.num_expression});
  } else {
    d.num_shape = std::min(k, kFlameShapeComponents);
    d.num_expression = k - d.num_shape;
    d.shapedirs = take_columns(shapedirs, v, k, 0, d.num_shape);
    d.exprdirs = take_columns(shapedirs, v, k, d.num_shape, d.num_expression);
  }

  const NpyArray& pd = file.get("posedirs");
  if (pd.shape.size() == 3) {
    d.posedirs = file.floats("posedirs", {v, 3, kNumPoseFeatures});
  } else {
    // smplx's layout: [36, V * 3] (the pickle's [V, 3, 36] reshaped and transposed).
    const std::vector<float> t = file.floats("posedirs", {kNumPoseFeatures, v * 3});
    d.posedirs.resize(v * 3 * kNumPoseFeatures);
    for (std::size_t f = 0; f < kNumPoseFeatures; ++f) {
      for (std::size_t r = 0; r < v * 3; ++r) d.posedirs[r * kNumPoseFeatures + f] = t[f * v * 3 + r];
    }
  }

  d.j_regressor = file.floats("J_regressor", {kNumJoints, v});
  d.weights = file.floats("weights", {v, kNumJoints});

  const auto kintree = file.ints("kintree_table", {2, kNumJoints});
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (kintree[kNumJoints + j] != static_cast<long long>(j)) file.fail("kintree_table", "row 1 must list joints 0..4 in order");
    const long long p = kintree[j];
    // The pickle stores the root's parent as uint32 4294967295 (= -1).
    d.parents[j] = (j == 0) ? -1 : static_cast<int>(p);
    if (j == 0 && p >= 0 && p < static_cast<long long>(kNumJoints)) file.fail("kintree_table", "joint 0 must be the root");
    if (j > 0 && (p < 0 || p >= static_cast<long long>(j))) file.fail("kintree_table", "parent of joint " + std::to_string(j) + " must be an earlier joint");
  }

  const NpyArray& fa = file.get("f");
  file.check_shape("f", fa, {0, 3});
  const auto faces = file.ints("f", {fa.shape[0], 3});
  for (std::size_t i = 0; i < fa.shape[0]; ++i) {
    std::array<int, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      const long long x = faces[i * 3 + c];
      if (x < 0 || x >= static_cast<long long>(v)) file.fail("f", "face " + std::to_string(i) + " has vertex index " + std::to_string(x) + " out of range");
      tri[c] = static_cast<int>(x);
    }
    d.faces.push_back(tri);
  }

  const auto lmk_faces = file.ints("lmk_faces_idx", {kNumLandmarks});
  const auto lmk_bary = file.floats("lmk_b_coords", {kNumLandmarks, 3});
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    if (lmk_faces[l] < 0 || lmk_faces[l] >= static_cast<long long>(d.faces.size())) {
      file.fail("lmk_faces_idx", "landmark " + std::to_string(l) + " names face " + std::to_string(lmk_faces[l]) + " out of range");
    }
    d.landmarks.face[l] = static_cast<int>(lmk_faces[l]);
    for (int c = 0; c < 3; ++c) d.landmarks.barycentric[l][c] = lmk_bary[l * 3 + c];
  }

  // Region masks: mask_<name> as vertex index lists, else derived from the landmarks.
  std::vector<float> lmk(kNumLandmarks * 3);
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    const auto& tri = d.faces[static_cast<std::size_t>(d.landmarks.face[l])];
    for (int c = 0; c < 3; ++c) {
      float acc = 0.0f;
      for (int k3 = 0; k3 < 3; ++k3) acc += d.landmarks.barycentric[l][k3] * d.v_template[static_cast<std::size_t>(tri[k3]) * 3 + c];
      lmk[l * 3 + c] = acc;
    }
  }
  for (HeadRegion r : kAllHeadRegions) {
    const std::string key = "mask_" + std::string(head_region_name(r));
    std::vector<int> ids;
    if (file.has(key)) {
      const NpyArray& m = file.get(key);
      file.check_shape(key, m, {0});
      for (long long x : file.ints(key, {m.shape[0]})) {
        if (x < 0 || x >= static_cast<long long>(v)) file.fail(key, "has vertex index " + std::to_string(x) + " out of range");
        ids.push_back(static_cast<int>(x));
      }
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    } else {
      ids = derive_region(r, d.v_template, lmk);
    }
    d.regions[static_cast<std::size_t>(r)] = std::move(ids);
  }
  return std::make_shared<const LinearHeadModel>(std::move(d));
}

}  // namespace t2s
