#pragma once
// A small CPU rasterizer for previews: z-buffered triangles with smooth (per-pixel interpolated
// normal) Lambert shading under a studio key/fill/rim light plus ambient, perspective or
// orthographic camera, supersampled for anti-aliasing. Shading is deferred: a visibility pass
// finds each sample's nearest face, then only visible samples are lit.
//
// Not thread-safe per object; separate Rasterizers may run on separate threads.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "think2sing/render/png-writer.h"

namespace t2s {

using Vec3f = std::array<float, 3>;

struct Camera {
  Vec3f eye{0.0f, 0.0f, 1.0f};     // metres
  Vec3f target{0.0f, 0.0f, 0.0f};
  Vec3f up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 20.0f;     // vertical field of view; 0 = orthographic
  float ortho_height = 0.3f;       // metres visible vertically when orthographic
};

struct DirectionalLight {
  Vec3f direction{0.0f, 0.0f, 1.0f};  // towards the light, world space (normalised on use)
  Vec3f color{1.0f, 1.0f, 1.0f};      // linear RGB intensity
};

// Key light upper left, soft fill right, rim from behind, warm-neutral ambient.
struct Lighting {
  std::vector<DirectionalLight> lights;
  Vec3f ambient{0.16f, 0.16f, 0.17f};
  float specular = 0.08f;          // Blinn-Phong sheen strength (0 = pure Lambert)
  float shininess = 24.0f;
  static Lighting studio();
};

// A triangle mesh to draw: positions [V * 3], faces, and per-vertex linear-RGB albedo [V * 3]
// (empty = `uniform_color`).
struct MeshView {
  const float* positions = nullptr;
  std::size_t num_vertices = 0;
  const std::vector<std::array<int, 3>>* faces = nullptr;
  const float* colors = nullptr;
  Vec3f uniform_color{0.8f, 0.65f, 0.55f};
  // Skip faces seen from behind: for a closed mesh whose faces are counter-clockwise seen from
  // outside (both head models) they are always hidden, and culling halves the visibility pass.
  bool cull_back_faces = false;
};

class Rasterizer {
 public:
  // Output size in pixels; `supersample` x `supersample` samples per pixel.
  Rasterizer(int width, int height, int supersample = 3);

  // Vertical gradient background (linear RGB), clears depth.
  void clear(const Vec3f& top, const Vec3f& bottom);
  void draw(const MeshView& mesh, const Camera& camera, const Lighting& lighting);
  // Box-filtered, sRGB-encoded 8-bit image.
  RgbImage resolve() const;
  // The same into the rectangle of `image` whose top-left corner is (x, y) (clipped).
  void resolve_into(RgbImage& image, int x, int y) const;

 private:
  int width_, height_, ss_;
  int w_, h_;                      // sample grid
  std::vector<float> color_;       // [h_ * w_ * 3], linear
  std::vector<float> depth_;       // [h_ * w_], camera distance
  std::vector<std::int32_t> face_;  // [h_ * w_], the face drawn by the current draw(), -1 = none
  std::vector<float> weights_;     // [h_ * w_ * 2], its barycentric weights w0, w1
};

}  // namespace t2s
