#include "think2sing/motion/motion-file.h"

#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/io/npz.h"

namespace t2s {

MotionSequence MotionSequence::zeros(std::size_t frames, std::size_t num_expressions, float fps, std::string head_model) {
  MotionSequence m;
  m.fps = fps;
  m.head_model = std::move(head_model);
  m.num_expressions = num_expressions;
  m.expression.assign(frames * num_expressions, 0.0f);
  m.jaw_pose.assign(frames * 3, 0.0f);
  m.neck_pose.assign(frames * 3, 0.0f);
  m.global_pose.assign(frames * 3, 0.0f);
  return m;
}

void validate_motion(const MotionSequence& m, const std::string& source) {
  auto fail = [&](const std::string& what) { throw UserError(source + ": " + what); };
  if (!(m.fps > 0.0f) || !std::isfinite(m.fps) || m.fps > 1000.0f) fail("fps must be in (0, 1000], got " + std::to_string(m.fps));
  const std::size_t t = m.frames();
  if (m.jaw_pose.size() != t * 3) fail("jaw_pose must have shape [T, 3]");
  if (m.neck_pose.size() != t * 3) fail("neck_pose has " + std::to_string(m.neck_pose.size() / 3) + " frames, jaw_pose " + std::to_string(t));
  if (m.global_pose.size() != t * 3) fail("global_pose has " + std::to_string(m.global_pose.size() / 3) + " frames, jaw_pose " + std::to_string(t));
  if (m.expression.size() != t * m.num_expressions) fail("expression must have shape [T, E] with T = " + std::to_string(t));
  if (!m.expression_names.empty() && m.expression_names.size() != m.num_expressions) {
    fail("expression_names has " + std::to_string(m.expression_names.size()) + " names for " +
         std::to_string(m.num_expressions) + " expression coefficients");
  }
  auto check = [&](const std::vector<float>& v, std::size_t width, const char* key) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) fail(std::string(key) + " holds a non-finite value (NaN/Inf) at frame " + std::to_string(i / width));
    }
  };
  check(m.expression, std::max<std::size_t>(1, m.num_expressions), "expression");
  check(m.jaw_pose, 3, "jaw_pose");
  check(m.neck_pose, 3, "neck_pose");
  check(m.global_pose, 3, "global_pose");
}

MotionSequence read_motion(const std::filesystem::path& path) {
  const std::string src = path.string();
  auto arrays = read_npz(path);
  auto need = [&](const char* key) -> const NpyArray& {
    auto it = arrays.find(key);
    if (it == arrays.end()) throw InputError(src, std::string("missing key '") + key + "' (not a think2sing motion file?)");
    return it->second;
  };
  auto matrix = [&](const NpyArray& a, const char* key, std::size_t cols) {
    if (a.shape.size() != 2 || (cols && a.shape[1] != cols)) {
      std::string got = "(";
      for (std::size_t i = 0; i < a.shape.size(); ++i) got += (i ? ", " : "") + std::to_string(a.shape[i]);
      got += ")";
      throw InputError(src, std::string(key) + " must have shape [T, " + (cols ? std::to_string(cols) : "E") + "], got " + got);
    }
    return a.to_float(src + ":" + key);
  };
  MotionSequence m;
  const NpyArray& jaw = need("jaw_pose");
  m.jaw_pose = matrix(jaw, "jaw_pose", 3);
  const std::size_t t = jaw.shape[0];
  const NpyArray& expr = need("expression");
  m.expression = matrix(expr, "expression", 0);
  m.num_expressions = expr.shape[1];
  if (expr.shape[0] != t) throw InputError(src, "expression has " + std::to_string(expr.shape[0]) + " frames, jaw_pose " + std::to_string(t));
  for (const char* key : {"neck_pose", "global_pose"}) {
    auto it = arrays.find(key);
    std::vector<float> v = it == arrays.end() ? std::vector<float>(t * 3, 0.0f) : matrix(it->second, key, 3);
    if (v.size() != t * 3) throw InputError(src, std::string(key) + " has " + std::to_string(v.size() / 3) + " frames, jaw_pose " + std::to_string(t));
    (std::string(key) == "neck_pose" ? m.neck_pose : m.global_pose) = std::move(v);
  }
  const NpyArray& fps = need("fps");
  if (fps.size() != 1) throw InputError(src, "fps must be a scalar");
  m.fps = static_cast<float>(fps.to_double(src + ":fps")[0]);
  if (auto it = arrays.find("head_model"); it != arrays.end()) {
    auto s = it->second.to_strings(src + ":head_model");
    if (s.size() != 1) throw InputError(src, "head_model must be a single string");
    m.head_model = s[0];
  }
  if (auto it = arrays.find("expression_names"); it != arrays.end()) {
    m.expression_names = it->second.to_strings(src + ":expression_names");
  }
  validate_motion(m, src);
  return m;
}

void write_motion(const std::filesystem::path& path, const MotionSequence& m) {
  validate_motion(m, path.string());
  const std::size_t t = m.frames();
  std::map<std::string, NpyArray> arrays;
  arrays["expression"] = npy_float32({t, m.num_expressions}, m.expression);
  arrays["jaw_pose"] = npy_float32({t, 3}, m.jaw_pose);
  arrays["neck_pose"] = npy_float32({t, 3}, m.neck_pose);
  arrays["global_pose"] = npy_float32({t, 3}, m.global_pose);
  arrays["fps"] = npy_float32_scalar(m.fps);
  arrays["head_model"] = npy_unicode({m.head_model}, true);
  if (!m.expression_names.empty()) arrays["expression_names"] = npy_unicode(m.expression_names, false);
  write_npz(path, arrays);
}

}  // namespace t2s
