#include "think2sing/render/rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

Vec3f sub(const Vec3f& a, const Vec3f& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3f cross(const Vec3f& a, const Vec3f& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
float dot(const Vec3f& a, const Vec3f& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3f normalized(const Vec3f& a) {
  const float n = std::sqrt(dot(a, a));
  return n > 0.0f ? Vec3f{a[0] / n, a[1] / n, a[2] / n} : Vec3f{0.0f, 0.0f, 1.0f};
}

float srgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float s) { return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f); }

// 8-bit sRGB encoding without a pow per pixel: the linear values at which lround(255 * srgb(x))
// steps from k - 1 to k (found by bisection), and per bucket of linear values the code at its
// lower edge; a lookup then moves up at most a step or two. Exactly lround(255 * srgb(x)).
struct SrgbEncoder {
  static constexpr int kBuckets = 4096;
  std::array<float, 257> threshold{};  // [k]: smallest x giving k; [0] = 0, [256] = +inf
  std::array<std::uint8_t, kBuckets + 1> bucket{};
  SrgbEncoder() {
    for (int k = 1; k < 256; ++k) {
      float lo = srgb_to_linear((k - 1.0f) / 255.0f), hi = srgb_to_linear(k / 255.0f);
      for (int it = 0; it < 40; ++it) {
        const float mid = 0.5f * (lo + hi);
        (std::lround(255.0f * srgb(mid)) >= k ? hi : lo) = mid;
      }
      threshold[static_cast<std::size_t>(k)] = hi;
    }
    threshold[256] = std::numeric_limits<float>::infinity();
    for (int b = 0; b <= kBuckets; ++b) bucket[static_cast<std::size_t>(b)] = slow(static_cast<float>(b) / kBuckets);
  }
  std::uint8_t slow(float linear) const {
    return static_cast<std::uint8_t>(std::upper_bound(threshold.begin() + 1, threshold.end() - 1, linear) - threshold.begin() - 1);
  }
  std::uint8_t operator()(float linear) const {
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    int k = bucket[static_cast<std::size_t>(linear * kBuckets)];
    while (linear >= threshold[static_cast<std::size_t>(k) + 1]) ++k;
    return static_cast<std::uint8_t>(k);
  }
};

const SrgbEncoder& srgb_encoder() {
  static const SrgbEncoder encoder;
  return encoder;
}

struct ScreenVertex {
  float x, y;   // sample coordinates
  float inv_z;  // 1 / camera depth (1 for orthographic)
  float depth;  // camera depth, for the z-buffer
};

}  // namespace

Lighting Lighting::studio() {
  Lighting l;
  l.lights = {
      {{-0.55f, 0.55f, 0.75f}, {0.95f, 0.92f, 0.86f}},  // key: upper left front, warm
      {{0.75f, 0.1f, 0.55f}, {0.32f, 0.35f, 0.42f}},    // fill: right, cool and soft
      {{0.1f, 0.6f, -0.8f}, {0.35f, 0.35f, 0.38f}},     // rim: behind and above
  };
  return l;
}

Rasterizer::Rasterizer(int width, int height, int supersample)
    : width_(width), height_(height), ss_(std::max(1, supersample)), w_(width * ss_), h_(height * ss_) {
  if (width <= 0 || height <= 0) throw InternalError("Rasterizer: size must be positive");
  color_.assign(static_cast<std::size_t>(w_) * h_ * 3, 0.0f);
  depth_.assign(static_cast<std::size_t>(w_) * h_, std::numeric_limits<float>::infinity());
}

void Rasterizer::clear(const Vec3f& top, const Vec3f& bottom) {
  for (int y = 0; y < h_; ++y) {
    const float t = static_cast<float>(y) / static_cast<float>(std::max(1, h_ - 1));
    for (int x = 0; x < w_; ++x) {
      float* c = color_.data() + (static_cast<std::size_t>(y) * w_ + x) * 3;
      for (int k = 0; k < 3; ++k) c[k] = top[k] + (bottom[k] - top[k]) * t;
    }
  }
  std::fill(depth_.begin(), depth_.end(), std::numeric_limits<float>::infinity());
}

void Rasterizer::draw(const MeshView& mesh, const Camera& camera, const Lighting& lighting) {
  const std::size_t nv = mesh.num_vertices;
  const auto& faces = *mesh.faces;
  const float* p = mesh.positions;

  // Smooth vertex normals: area-weighted face normals.
  std::vector<Vec3f> normals(nv, Vec3f{0.0f, 0.0f, 0.0f});
  for (const auto& f : faces) {
    const Vec3f a{p[f[0] * 3], p[f[0] * 3 + 1], p[f[0] * 3 + 2]};
    const Vec3f b{p[f[1] * 3], p[f[1] * 3 + 1], p[f[1] * 3 + 2]};
    const Vec3f c{p[f[2] * 3], p[f[2] * 3 + 1], p[f[2] * 3 + 2]};
    const Vec3f n = cross(sub(b, a), sub(c, a));
    for (int i : f) {
      for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(i)][k] += n[k];
    }
  }
  for (auto& n : normals) n = normalized(n);

  // Camera basis: forward = target - eye; right = forward x up; camera looks down -z.
  const Vec3f fwd = normalized(sub(camera.target, camera.eye));
  const Vec3f right = normalized(cross(fwd, camera.up));
  const Vec3f up = cross(right, fwd);
  const bool ortho = camera.fov_y_degrees <= 0.0f;
  const float focal = ortho ? static_cast<float>(h_) / camera.ortho_height
                            : 0.5f * static_cast<float>(h_) / std::tan(0.5f * camera.fov_y_degrees * 3.14159265f / 180.0f);
  std::vector<ScreenVertex> sv(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3f d = sub({p[i * 3], p[i * 3 + 1], p[i * 3 + 2]}, camera.eye);
    const float cx = dot(d, right), cy = dot(d, up), cz = dot(d, fwd);
    const float s = ortho ? focal : focal / std::max(cz, 1e-4f);
    sv[i] = {0.5f * w_ + cx * s, 0.5f * h_ - cy * s, ortho ? 1.0f : 1.0f / std::max(cz, 1e-4f), cz};
  }

  std::vector<Vec3f> light_dirs, halfway;
  for (const auto& l : lighting.lights) {
    light_dirs.push_back(normalized(l.direction));
    halfway.push_back(normalized(sub(light_dirs.back(), fwd)));
  }

  // Pass 1, visibility: the nearest face of each sample and its perspective-correct barycentric
  // weights. Shading waits for pass 2, so hidden surfaces (the far side of a closed head) cost no
  // lighting.
  face_.assign(depth_.size(), -1);
  weights_.resize(depth_.size() * 2);
  int bx0 = w_, by0 = h_, bx1 = -1, by1 = -1;  // the samples this call may have written
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const auto& f = faces[fi];
    const ScreenVertex& a = sv[static_cast<std::size_t>(f[0])];
    const ScreenVertex& b = sv[static_cast<std::size_t>(f[1])];
    const ScreenVertex& c = sv[static_cast<std::size_t>(f[2])];
    if (a.depth <= 0.0f || b.depth <= 0.0f || c.depth <= 0.0f) continue;
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (std::abs(area) < 1e-12f) continue;
    // Screen y points down, so a face counter-clockwise towards the camera has a negative area.
    if (mesh.cull_back_faces && area > 0.0f) continue;
    const float inv_area = 1.0f / area;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(w_ - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(h_ - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    if (x0 > x1 || y0 > y1) continue;
    bx0 = std::min(bx0, x0);
    by0 = std::min(by0, y0);
    bx1 = std::max(bx1, x1);
    by1 = std::max(by1, y1);
    for (int y = y0; y <= y1; ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x) + 0.5f;
        float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
        float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
        float w2 = 1.0f - w0 - w1;
        if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
        // Perspective-correct weights.
        const float q0 = w0 * a.inv_z, q1 = w1 * b.inv_z, q2 = w2 * c.inv_z, qs = q0 + q1 + q2;
        w0 = q0 / qs;
        w1 = q1 / qs;
        w2 = q2 / qs;
        const float depth = w0 * a.depth + w1 * b.depth + w2 * c.depth;
        const std::size_t idx = static_cast<std::size_t>(y) * w_ + x;
        if (depth >= depth_[idx]) continue;
        depth_[idx] = depth;
        face_[idx] = static_cast<std::int32_t>(fi);
        weights_[idx * 2] = w0;
        weights_[idx * 2 + 1] = w1;
      }
    }
  }

  // x^shininess; by repeated squaring for a whole exponent (the usual case), pow otherwise.
  const float e = lighting.shininess;
  const bool whole = e >= 0.0f && e <= 256.0f && e == std::floor(e);
  const auto sheen = [whole, e, ie = static_cast<unsigned>(e)](float x) {
    if (!whole) return std::pow(x, e);
    float result = 1.0f;
    for (unsigned k = ie; k; k >>= 1, x *= x) {
      if (k & 1) result *= x;
    }
    return result;
  };

  // Pass 2, shading: smooth normals and albedo interpolated, Lambert + Blinn-Phong per light.
  for (int y = by0; y <= by1; ++y) {
    for (int x = bx0; x <= bx1; ++x) {
      const std::size_t idx = static_cast<std::size_t>(y) * w_ + x;
      if (face_[idx] < 0) continue;
      const auto& f = faces[static_cast<std::size_t>(face_[idx])];
      const float w0 = weights_[idx * 2], w1 = weights_[idx * 2 + 1], w2 = 1.0f - w0 - w1;
      Vec3f n{0.0f, 0.0f, 0.0f}, albedo = mesh.uniform_color;
      for (int k = 0; k < 3; ++k) {
        n[k] = w0 * normals[f[0]][k] + w1 * normals[f[1]][k] + w2 * normals[f[2]][k];
        if (mesh.colors) {
          albedo[k] = w0 * mesh.colors[f[0] * 3 + k] + w1 * mesh.colors[f[1] * 3 + k] + w2 * mesh.colors[f[2] * 3 + k];
        }
      }
      n = normalized(n);
      if (dot(n, fwd) > 0.0f) n = {-n[0], -n[1], -n[2]};  // two-sided: inner surfaces (mouth) face the camera
      Vec3f out = {albedo[0] * lighting.ambient[0], albedo[1] * lighting.ambient[1], albedo[2] * lighting.ambient[2]};
      for (std::size_t l = 0; l < light_dirs.size(); ++l) {
        const float diffuse = std::max(0.0f, dot(n, light_dirs[l]));
        const float h = dot(n, halfway[l]);
        const float spec = diffuse > 0.0f && h > 0.0f ? lighting.specular * sheen(h) : 0.0f;
        for (int k = 0; k < 3; ++k) out[k] += lighting.lights[l].color[k] * (albedo[k] * diffuse + spec);
      }
      float* dst = color_.data() + idx * 3;
      dst[0] = out[0];
      dst[1] = out[1];
      dst[2] = out[2];
    }
  }
}

RgbImage Rasterizer::resolve() const {
  RgbImage img(width_, height_);
  resolve_into(img, 0, 0);
  return img;
}

void Rasterizer::resolve_into(RgbImage& image, int ox, int oy) const {
  const SrgbEncoder& encode = srgb_encoder();
  const float norm = 1.0f / static_cast<float>(ss_ * ss_);
  const int x_begin = std::max(0, -ox), x_end = std::min(width_, image.width - ox);
  const int y_begin = std::max(0, -oy), y_end = std::min(height_, image.height - oy);
  for (int y = y_begin; y < y_end; ++y) {
    for (int x = x_begin; x < x_end; ++x) {
      float acc[3] = {0.0f, 0.0f, 0.0f};
      for (int sy = 0; sy < ss_; ++sy) {
        const float* c = color_.data() + ((static_cast<std::size_t>(y) * ss_ + sy) * w_ + static_cast<std::size_t>(x) * ss_) * 3;
        for (int sx = 0; sx < ss_; ++sx) {
          for (int k = 0; k < 3; ++k) acc[k] += c[sx * 3 + k];
        }
      }
      std::uint8_t* dst = image.at(ox + x, oy + y);
      for (int k = 0; k < 3; ++k) dst[k] = encode(acc[k] * norm);
    }
  }
}

}  // namespace t2s
