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
// lower edge; a lookup then moves up at most one step. Exactly lround(255 * srgb(x)).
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
    // The curve climbs at most 255 * 12.92 = 3295 codes per unit (at black), 0.8 per bucket: a
    // bucket holds at most one step, so one comparison finishes the lookup.
    const int k = bucket[static_cast<std::size_t>(linear * kBuckets)];
    return static_cast<std::uint8_t>(k + (linear >= threshold[static_cast<std::size_t>(k) + 1]));
  }
};

const SrgbEncoder& srgb_encoder() {
  static const SrgbEncoder encoder;
  return encoder;
}

// How far (in samples) a row's span reaches beyond where its edge functions cross zero: covers
// the rounding between the span's arithmetic and the per-sample stepping.
constexpr float kSpanSlack = 0.01f;

struct ScreenVertex {
  float x, y;      // sample coordinates
  float depth;     // camera depth
  float nearness;  // the z-buffer's key, affine on the screen: 1 / depth, or -depth when orthographic
};

// Screen-space barycentric weights (w0, w1) of point (px, py) in face (a, b, c); w2 = 1 - w0 - w1.
std::array<float, 2> edge_weights(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, float inv_area,
                                  float px, float py) {
  return {((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area,
          ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area};
}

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

struct Rasterizer::Scratch {
  std::vector<Vec3f> normals;                // [V]
  std::vector<ScreenVertex> screen;          // [V]
  std::vector<char> lit_needed;              // [V], a vertex of a face rasterized
  std::vector<Vec3f> shaded;                 // [V], linear colour: albedo x light + sheen
  std::vector<float> inv_areas;              // [F], 1 / screen area of the faces rasterized
};

Rasterizer::~Rasterizer() = default;
Rasterizer::Rasterizer(Rasterizer&&) noexcept = default;
Rasterizer& Rasterizer::operator=(Rasterizer&&) noexcept = default;

Rasterizer::Rasterizer(int width, int height, int supersample)
    : width_(width),
      height_(height),
      ss_(std::max(1, supersample)),
      w_(width * ss_),
      h_(height * ss_),
      scratch_(std::make_unique<Scratch>()) {
  if (width <= 0 || height <= 0) throw InternalError("Rasterizer: size must be positive");
  const std::size_t samples = static_cast<std::size_t>(w_) * h_;
  background_.assign(static_cast<std::size_t>(h_), Vec3f{0.0f, 0.0f, 0.0f});
  backdrop_.assign(static_cast<std::size_t>(height_) * 3, 0);
  drawn_ = RgbImage(width_, height_);
  near_.assign(samples, -std::numeric_limits<float>::infinity());
  face_.assign(samples, -1);
}

void Rasterizer::clear(const Vec3f& top, const Vec3f& bottom) {
  for (int y = 0; y < h_; ++y) {
    const float t = static_cast<float>(y) / static_cast<float>(std::max(1, h_ - 1));
    for (int k = 0; k < 3; ++k) background_[static_cast<std::size_t>(y)][k] = top[k] + (bottom[k] - top[k]) * t;
  }
  const SrgbEncoder& encode = srgb_encoder();
  const float norm = 1.0f / static_cast<float>(ss_ * ss_);
  for (int y = 0; y < height_; ++y) {
    float sum[3] = {0.0f, 0.0f, 0.0f};
    for (int sy = 0; sy < ss_; ++sy) {
      for (int sx = 0; sx < ss_; ++sx) {
        for (int k = 0; k < 3; ++k) sum[k] += background_[static_cast<std::size_t>(y * ss_ + sy)][k];
      }
    }
    for (int k = 0; k < 3; ++k) backdrop_[static_cast<std::size_t>(y) * 3 + k] = encode(sum[k] * norm);
  }
  drawn_x0_ = drawn_y0_ = 0;
  drawn_x1_ = drawn_y1_ = -1;
  has_mesh_ = false;
}

// Compiled twice, for baseline x86-64 and for AVX2 (x86-64-v3), the copy chosen at load time by the
// CPU (4-8 % of a frame on this VM); without -ffp-contract both give the same pixels.
__attribute__((target_clones("default", "arch=x86-64-v3"))) void Rasterizer::draw(const MeshView& mesh, const Camera& camera, const Lighting& lighting) {
  if (has_mesh_) throw InternalError("Rasterizer: one draw() per clear()");
  has_mesh_ = true;
  const std::size_t nv = mesh.num_vertices;
  const auto& faces = *mesh.faces;
  const float* p = mesh.positions;

  // Smooth vertex normals: area-weighted face normals.
  std::vector<Vec3f>& normals = scratch_->normals;
  normals.assign(nv, Vec3f{0.0f, 0.0f, 0.0f});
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
  std::vector<ScreenVertex>& sv = scratch_->screen;
  sv.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3f d = sub({p[i * 3], p[i * 3 + 1], p[i * 3 + 2]}, camera.eye);
    const float cx = dot(d, right), cy = dot(d, up), cz = dot(d, fwd);
    const float s = ortho ? focal : focal / std::max(cz, 1e-4f);
    sv[i] = {0.5f * w_ + cx * s, 0.5f * h_ - cy * s, cz, ortho ? -cz : 1.0f / std::max(cz, 1e-4f)};
  }

  // Pass 1, visibility: the nearest face of each sample. Nearness is affine on the screen, so the
  // depth test needs no division; the barycentric weights step along a row by their constant
  // x-derivative from a start computed afresh on each row, over the span where they can all be
  // >= 0. Lighting and colour wait for pass 2, so hidden surfaces (the far side of a closed head)
  // cost nothing more.
  int bx0 = w_, by0 = h_, bx1 = -1, by1 = -1;  // the samples this call may have written
  std::vector<char>& lit_needed = scratch_->lit_needed;
  lit_needed.assign(nv, 0);
  std::vector<float>& inv_areas = scratch_->inv_areas;
  inv_areas.resize(faces.size());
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
    // The samples whose centres (x + 0.5, y + 0.5) can lie in the face's bounding box; clamped
    // to the grid before truncation (baseline x86-64 has no cheap floor).
    const float fx0 = std::max(0.0f, std::min({a.x, b.x, c.x})), fx1 = std::min(static_cast<float>(w_ - 1), std::max({a.x, b.x, c.x}));
    const float fy0 = std::max(0.0f, std::min({a.y, b.y, c.y})), fy1 = std::min(static_cast<float>(h_ - 1), std::max({a.y, b.y, c.y}));
    if (!(fx0 <= fx1 && fy0 <= fy1)) continue;
    const int x0 = static_cast<int>(fx0), x1 = static_cast<int>(fx1), y0 = static_cast<int>(fy0), y1 = static_cast<int>(fy1);
    const float inv_area = 1.0f / area;
    inv_areas[fi] = inv_area;
    for (int i : f) lit_needed[static_cast<std::size_t>(i)] = 1;
    bx0 = std::min(bx0, x0);
    by0 = std::min(by0, y0);
    bx1 = std::max(bx1, x1);
    by1 = std::max(by1, y1);
    const float dw0 = (b.y - c.y) * inv_area, dw1 = (c.y - a.y) * inv_area;  // per sample along x
    const float dw[3] = {dw0, dw1, -dw0 - dw1};
    // -1 / dw: the span's bounds are then a product per edge and row, not a division.
    const float neg_inv_dw[3] = {dw[0] != 0.0f ? -1.0f / dw[0] : 0.0f, dw[1] != 0.0f ? -1.0f / dw[1] : 0.0f,
                                 dw[2] != 0.0f ? -1.0f / dw[2] : 0.0f};
    const float px0 = static_cast<float>(x0) + 0.5f, last = static_cast<float>(x1 - x0);
    for (int y = y0; y <= y1; ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      auto [w0, w1] = edge_weights(a, b, c, inv_area, px0, py);
      // The row's span where every weight is >= 0 (t = x - x0), widened by a hundredth of a
      // sample against rounding; the per-sample test below stays the judge.
      const float w[3] = {w0, w1, 1.0f - w0 - w1};
      float lo = 0.0f, hi = last;
      for (int k = 0; k < 3; ++k) {
        if (dw[k] > 0.0f) {
          lo = std::max(lo, w[k] * neg_inv_dw[k] - kSpanSlack);
        } else if (dw[k] < 0.0f) {
          hi = std::min(hi, w[k] * neg_inv_dw[k] + kSpanSlack);
        } else if (w[k] < 0.0f) {
          hi = -1.0f;
        }
      }
      if (!(lo <= hi)) continue;
      // lo and hi in [0, last]: the first whole t >= lo and the last <= hi.
      int first = static_cast<int>(lo);
      first += static_cast<float>(first) < lo;
      const int end = x0 + static_cast<int>(hi);
      w0 += dw0 * static_cast<float>(first);
      w1 += dw1 * static_cast<float>(first);
      const std::size_t row = static_cast<std::size_t>(y) * w_;
      for (int x = x0 + first; x <= end; ++x, w0 += dw0, w1 += dw1) {
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
        const float nearness = w0 * a.nearness + w1 * b.nearness + w2 * c.nearness;
        const std::size_t idx = row + static_cast<std::size_t>(x);
        if (nearness <= near_[idx]) continue;
        near_[idx] = nearness;
        face_[idx] = static_cast<std::int32_t>(fi);
      }
    }
  }
  if (bx1 < bx0) return;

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

  // The colour at each vertex of the faces drawn: albedo x light (Lambert + Blinn-Phong per light,
  // two-sided: a normal turned away from the camera is flipped, so inner surfaces such as the
  // mouth's are lit) + sheen. A sample interpolates the vertices' colours; at the head's vertex
  // density (a few pixels apart) this matches lighting every sample (interpolated light and albedo
  // were 41-45 dB PSNR from it on the head gallery; interpolating their product instead moved the
  // ICT preview's frames by 47-53 dB).
  std::vector<Vec3f> light_dirs, halfway;
  for (const auto& l : lighting.lights) {
    light_dirs.push_back(normalized(l.direction));
    halfway.push_back(normalized(sub(light_dirs.back(), fwd)));
  }
  std::vector<Vec3f>& shaded = scratch_->shaded;
  shaded.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!lit_needed[i]) continue;
    Vec3f n = normals[i];
    if (dot(n, fwd) > 0.0f) n = {-n[0], -n[1], -n[2]};
    Vec3f light = lighting.ambient, shine{0.0f, 0.0f, 0.0f};
    for (std::size_t l = 0; l < light_dirs.size(); ++l) {
      const float diffuse = std::max(0.0f, dot(n, light_dirs[l]));
      const float h = dot(n, halfway[l]);
      const float spec = diffuse > 0.0f && h > 0.0f ? lighting.specular * sheen(h) : 0.0f;
      for (int k = 0; k < 3; ++k) {
        light[k] += lighting.lights[l].color[k] * diffuse;
        shine[k] += lighting.lights[l].color[k] * spec;
      }
    }
    for (int k = 0; k < 3; ++k) {
      const float albedo = mesh.colors ? mesh.colors[i * 3 + k] : mesh.uniform_color[k];
      shaded[i][k] = albedo * light[k] + shine[k];
    }
  }

  // The linear colour of a face at sample-grid point (px, py): its vertices' colours interpolated
  // with the screen's barycentric weights (affine: across a face a few pixels wide the camera's
  // depth changes by well under a percent, so perspective correction changes nothing visible).
  const auto shade = [&](std::int32_t face, float px, float py) {
    const auto& f = faces[static_cast<std::size_t>(face)];
    const auto i0 = static_cast<std::size_t>(f[0]), i1 = static_cast<std::size_t>(f[1]), i2 = static_cast<std::size_t>(f[2]);
    const auto [w0, w1] = edge_weights(sv[i0], sv[i1], sv[i2], inv_areas[static_cast<std::size_t>(face)], px, py);
    const float w2 = 1.0f - w0 - w1;
    const Vec3f &c0 = shaded[i0], &c1 = shaded[i1], &c2 = shaded[i2];
    return Vec3f{w0 * c0[0] + w1 * c1[0] + w2 * c2[0], w0 * c0[1] + w1 * c1[1] + w2 * c2[1],
                 w0 * c0[2] + w1 * c1[2] + w2 * c2[2]};
  };

  // Pass 2, shading and resolving the pixels over the drawn samples: a pixel whose samples all
  // see one face is coloured once at its centre; other pixels (the edges, where anti-aliasing
  // happens) sum their samples' faces and the backdrop. The samples drawn go back to empty.
  const SrgbEncoder& encode = srgb_encoder();
  const int ss = ss_;
  const float norm = 1.0f / static_cast<float>(ss * ss), half = 0.5f * static_cast<float>(ss);
  drawn_x0_ = bx0 / ss, drawn_y0_ = by0 / ss, drawn_x1_ = bx1 / ss, drawn_y1_ = by1 / ss;
  for (int py = drawn_y0_; py <= drawn_y1_; ++py) {
    for (int px = drawn_x0_; px <= drawn_x1_; ++px) {
      const std::size_t first = static_cast<std::size_t>(py * ss) * w_ + static_cast<std::size_t>(px * ss);
      const std::int32_t face = face_[first];
      bool uniform = face >= 0;
      for (int sy = 0; sy < ss && uniform; ++sy) {
        const std::int32_t* row = face_.data() + first + static_cast<std::size_t>(sy) * w_;
        for (int sx = 0; sx < ss; ++sx) uniform = uniform && row[sx] == face;
      }
      float sum[3];
      if (uniform) {
        const Vec3f c = shade(face, static_cast<float>(px * ss) + half, static_cast<float>(py * ss) + half);
        for (int k = 0; k < 3; ++k) sum[k] = c[k] * static_cast<float>(ss * ss);
      } else {
        sum[0] = sum[1] = sum[2] = 0.0f;
        for (int sy = 0; sy < ss; ++sy) {
          const std::size_t row = first + static_cast<std::size_t>(sy) * w_;
          const float* bg = background_[static_cast<std::size_t>(py * ss + sy)].data();
          for (int sx = 0; sx < ss; ++sx) {
            const std::int32_t fi = face_[row + sx];
            if (fi < 0) {
              for (int k = 0; k < 3; ++k) sum[k] += bg[k];
            } else {
              const Vec3f c = shade(fi, static_cast<float>(px * ss + sx) + 0.5f, static_cast<float>(py * ss + sy) + 0.5f);
              for (int k = 0; k < 3; ++k) sum[k] += c[k];
            }
          }
        }
      }
      std::uint8_t* dst = drawn_.at(px, py);
      for (int k = 0; k < 3; ++k) dst[k] = encode(sum[k] * norm);
      for (int sy = 0; sy < ss; ++sy) {
        const std::size_t row = first + static_cast<std::size_t>(sy) * w_;
        for (int sx = 0; sx < ss; ++sx) {
          if (face_[row + sx] < 0) continue;
          face_[row + sx] = -1;
          near_[row + sx] = -std::numeric_limits<float>::infinity();
        }
      }
    }
  }
}

RgbImage Rasterizer::resolve() const {
  RgbImage img(width_, height_);
  resolve_into(img, 0, 0);
  return img;
}

void Rasterizer::resolve_into(RgbImage& image, int ox, int oy) const {
  const int x_begin = std::max(0, -ox), x_end = std::min(width_, image.width - ox);
  const int y_begin = std::max(0, -oy), y_end = std::min(height_, image.height - oy);
  for (int y = y_begin; y < y_end; ++y) {
    const std::uint8_t* bg = backdrop(y);
    // Backdrop, the drawn span of the row, backdrop.
    const bool row_drawn = y >= drawn_y0_ && y <= drawn_y1_;
    const int d0 = row_drawn ? std::clamp(drawn_x0_, x_begin, x_end) : x_end;
    const int d1 = row_drawn ? std::clamp(drawn_x1_ + 1, d0, x_end) : x_end;
    std::uint8_t* dst = image.at(ox + x_begin, oy + y);
    for (int x = x_begin; x < d0; ++x, dst += 3) dst[0] = bg[0], dst[1] = bg[1], dst[2] = bg[2];
    if (d1 > d0) std::copy_n(drawn_.at(d0, y), static_cast<std::size_t>(d1 - d0) * 3, dst);
    dst += static_cast<std::size_t>(d1 - d0) * 3;
    for (int x = d1; x < x_end; ++x, dst += 3) dst[0] = bg[0], dst[1] = bg[1], dst[2] = bg[2];
  }
}

}  // namespace t2s
