#pragma once
// A small CPU rasterizer for previews: z-buffered triangles lit under a studio key/fill/rim light
// plus ambient (Lambert + Blinn-Phong at the vertices: each vertex's colour, albedo x light +
// sheen, interpolated across the face), perspective or orthographic camera, supersampled for
// anti-aliasing. Shading is deferred: a visibility pass finds each sample's nearest face, then
// only visible samples are coloured, and a pixel whose samples all see one face is coloured once,
// at its centre (multisampling: edges are anti-aliased, interiors cost one shading per pixel).
// The frame is resolved to 8-bit sRGB as it is shaded, so no per-sample colour buffer exists.
//
// Not thread-safe per object; separate Rasterizers may run on separate threads.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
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
  ~Rasterizer();
  Rasterizer(Rasterizer&&) noexcept;
  Rasterizer& operator=(Rasterizer&&) noexcept;

  // Vertical gradient background (linear RGB); forgets the mesh drawn since the last clear.
  void clear(const Vec3f& top, const Vec3f& bottom);
  // Draws one mesh over the background: once per clear() (InternalError otherwise).
  void draw(const MeshView& mesh, const Camera& camera, const Lighting& lighting);
  // Box-filtered, sRGB-encoded 8-bit image.
  RgbImage resolve() const;
  // The same into the rectangle of `image` whose top-left corner is (x, y) (clipped).
  void resolve_into(RgbImage& image, int x, int y) const;

 private:
  // The backdrop's 8-bit colour for pixel row y (one colour per row: the gradient is vertical).
  const std::uint8_t* backdrop(int y) const { return backdrop_.data() + static_cast<std::size_t>(y) * 3; }

  int width_, height_, ss_;
  int w_, h_;                        // sample grid
  std::vector<Vec3f> background_;    // [h_], the gradient's linear colour of each sample row
  std::vector<std::uint8_t> backdrop_;  // [height_ * 3], each pixel row's resolved backdrop
  RgbImage drawn_;                   // [height_, width_]: the resolved frame inside drawn_x0_..y1_
  int drawn_x0_ = 0, drawn_y0_ = 0, drawn_x1_ = -1, drawn_y1_ = -1;  // pixels draw() wrote (inclusive)
  bool has_mesh_ = false;            // draw() ran since the last clear()
  // Per sample, used inside draw() only and left at their empty values between draws:
  // nearness of the nearest surface (affine on the screen: 1 / camera depth, or -depth when
  // orthographic; -inf = none) and its face (-1 = none).
  std::vector<float> near_;
  std::vector<std::int32_t> face_;
  struct Scratch;                    // draw()'s per-vertex and per-face arrays, kept between frames
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace t2s
