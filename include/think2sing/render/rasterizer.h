#pragma once
// A small CPU rasterizer for previews: z-buffered triangles with smooth (per-pixel interpolated
// normal) Lambert shading under a studio key/fill/rim light plus ambient, perspective or
// orthographic camera, supersampled for anti-aliasing.
//
// Not thread-safe per object; separate Rasterizers may run on separate threads.
#include <array>
#include <cstddef>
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

 private:
  int width_, height_, ss_;
  int w_, h_;                      // sample grid
  std::vector<float> color_;       // [h_ * w_ * 3], linear
  std::vector<float> depth_;       // [h_ * w_], camera distance
};

}  // namespace t2s
