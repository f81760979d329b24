#include "think2sing/render/rasterizer.h"

#include <algorithm>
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

  for (const auto& f : faces) {
    const ScreenVertex& a = sv[static_cast<std::size_t>(f[0])];
    const ScreenVertex& b = sv[static_cast<std::size_t>(f[1])];
    const ScreenVertex& c = sv[static_cast<std::size_t>(f[2])];
    if (a.depth <= 0.0f || b.depth <= 0.0f || c.depth <= 0.0f) continue;
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(w_ - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(h_ - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x) + 0.5f;
        float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
        float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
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
          const float spec = diffuse > 0.0f ? lighting.specular * std::pow(std::max(0.0f, dot(n, halfway[l])), lighting.shininess) : 0.0f;
          for (int k = 0; k < 3; ++k) out[k] += lighting.lights[l].color[k] * (albedo[k] * diffuse + spec);
        }
        float* dst = color_.data() + idx * 3;
        dst[0] = out[0];
        dst[1] = out[1];
        dst[2] = out[2];
      }
    }
  }
}

RgbImage Rasterizer::resolve() const {
  RgbImage img(width_, height_);
  const float norm = 1.0f / static_cast<float>(ss_ * ss_);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      float acc[3] = {0.0f, 0.0f, 0.0f};
      for (int sy = 0; sy < ss_; ++sy) {
        for (int sx = 0; sx < ss_; ++sx) {
          const float* c = color_.data() + ((static_cast<std::size_t>(y) * ss_ + sy) * w_ + x * ss_ + sx) * 3;
          for (int k = 0; k < 3; ++k) acc[k] += c[k];
        }
      }
      std::uint8_t* dst = img.at(x, y);
      for (int k = 0; k < 3; ++k) dst[k] = static_cast<std::uint8_t>(std::lround(255.0f * srgb(acc[k] * norm)));
    }
  }
  return img;
}

}  // namespace t2s
