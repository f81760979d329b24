#include "think2sing/render/head-gallery.h"

#include <algorithm>
#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/render/mouth-light.h"
#include "think2sing/render/rasterizer.h"

namespace t2s {
namespace {

constexpr float kPi = 3.14159265f;

}  // namespace

Camera gallery_camera(GalleryView view) {
  const float azimuth = view == GalleryView::kFront ? 0.0f : (view == GalleryView::kThreeQuarter ? -38.0f : -90.0f);
  const float a = azimuth * kPi / 180.0f, distance = 1.25f;
  Camera c;
  c.target = {0.0f, -0.028f, 0.0f};
  c.eye = {distance * std::sin(a), 0.06f, distance * std::cos(a)};
  c.fov_y_degrees = 16.0f;
  return c;
}

std::vector<GalleryPose> gallery_poses(const HeadModel& head) {
  const auto& names = head.expression_names();
  const bool jaw_blendshape = std::find(names.begin(), names.end(), "jawOpen") != names.end();
  std::vector<GalleryPose> all;
  // A pose with the jaw open by `open` (ARKit jawOpen units): the head's jawOpen blendshape, or
  // its jaw joint at open * kJawOpenRadians.
  auto add = [&](std::string name, std::vector<std::pair<std::string, float>> w, float open = 0.0f, HeadPose pose = {}) {
    if (open > 0.0f && jaw_blendshape) w.emplace_back("jawOpen", open);
    if (open > 0.0f && !jaw_blendshape) pose.jaw = {open * kJawOpenRadians, 0.0f, 0.0f};
    all.push_back({std::move(name), std::move(w), pose});
  };
  add("neutral", {});
  add("a", {{"mouthLowerDownLeft", 0.3f}, {"mouthLowerDownRight", 0.3f}, {"mouthUpperUpLeft", 0.15f},
            {"mouthUpperUpRight", 0.15f}}, 0.75f);
  add("u", {{"mouthPucker", 0.8f}, {"mouthFunnel", 0.6f}}, 0.15f);
  add("m", {{"mouthClose", 0.1f}, {"mouthPressLeft", 0.5f}, {"mouthPressRight", 0.5f}, {"mouthRollLower", 0.2f}});
  add("smile", {{"mouthSmileLeft", 1.0f}, {"mouthSmileRight", 1.0f}, {"cheekSquintLeft", 0.6f}, {"cheekSquintRight", 0.6f},
                {"eyeSquintLeft", 0.3f}, {"eyeSquintRight", 0.3f}});
  add("brows-up", {{"browInnerUp", 1.0f}, {"browOuterUpLeft", 1.0f}, {"browOuterUpRight", 1.0f}, {"eyeWideLeft", 0.6f},
                   {"eyeWideRight", 0.6f}});
  add("blink", {{"eyeBlinkLeft", 1.0f}, {"eyeBlinkRight", 1.0f}});
  add("jaw-open", {}, 1.0f);
  add("frown", {{"mouthFrownLeft", 1.0f}, {"mouthFrownRight", 1.0f}, {"browDownLeft", 1.0f}, {"browDownRight", 1.0f},
                {"noseSneerLeft", 0.4f}, {"noseSneerRight", 0.4f}});
  add("pucker", {{"mouthPucker", 1.0f}});
  add("tongue-out", {{"tongueOut", 1.0f}}, 0.45f);
  HeadPose turn;
  turn.neck = {0.08f, 0.5f, 0.06f};
  add("head-turned", {}, 0.0f, turn);
  std::vector<GalleryPose> usable;
  for (auto& p : all) {
    bool ok = true;
    for (const auto& [name, w] : p.weights) {
      ok = ok && std::find(names.begin(), names.end(), name) != names.end();
    }
    if (ok) usable.push_back(std::move(p));
  }
  return usable;
}

RgbImage render_head(const HeadModel& head, const std::vector<float>& colors, const GalleryPose& pose, GalleryView view,
                     int size) {
  const auto& names = head.expression_names();
  std::vector<float> psi(head.num_expressions(), 0.0f);
  for (const auto& [name, w] : pose.weights) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InternalError("gallery: head '" + head.id() + "' has no expression " + name);
    psi[static_cast<std::size_t>(it - names.begin())] = w;
  }
  std::vector<float> verts(head.num_vertices() * 3);
  head.vertices(pose.pose, psi.data(), psi.size(), nullptr, 0, verts.data());

  std::vector<float> shaded;
  if (!colors.empty()) shade_mouth_inside(head, verts.data(), colors.data(), shaded);
  Rasterizer r(size, size, 3);
  r.clear(kBackdropTop, kBackdropBottom);
  MeshView mesh;
  mesh.positions = verts.data();
  mesh.num_vertices = head.num_vertices();
  mesh.faces = &head.faces();
  mesh.colors = shaded.empty() ? nullptr : shaded.data();
  r.draw(mesh, gallery_camera(view), Lighting::studio());
  return r.resolve();
}

std::vector<std::filesystem::path> write_head_gallery(const HeadModel& head, const std::vector<float>& colors,
                                                      const std::filesystem::path& dir, int size) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UserError("cannot create output directory '" + dir.string() + "': " + ec.message());
  std::vector<std::filesystem::path> written;
  std::vector<RgbImage> tiles;
  const int tile = std::max(64, size * 3 / 8);
  for (const auto& pose : gallery_poses(head)) {
    for (GalleryView view : {GalleryView::kFront, GalleryView::kThreeQuarter}) {
      const RgbImage img = render_head(head, colors, pose, view, size);
      const auto path = dir / (pose.name + (view == GalleryView::kFront ? "-front.png" : "-34.png"));
      write_png(path, img);
      written.push_back(path);
      // Tile: box-downsampled still.
      RgbImage t(tile, tile);
      for (int y = 0; y < tile; ++y) {
        for (int x = 0; x < tile; ++x) {
          const int x0 = x * size / tile, x1 = std::max(x0 + 1, (x + 1) * size / tile);
          const int y0 = y * size / tile, y1 = std::max(y0 + 1, (y + 1) * size / tile);
          for (int k = 0; k < 3; ++k) {
            int acc = 0;
            for (int yy = y0; yy < y1; ++yy) {
              for (int xx = x0; xx < x1; ++xx) acc += img.at(xx, yy)[k];
            }
            t.at(x, y)[k] = static_cast<std::uint8_t>(acc / ((x1 - x0) * (y1 - y0)));
          }
        }
      }
      tiles.push_back(std::move(t));
    }
  }
  GalleryPose neutral;
  neutral.name = "neutral";
  const auto profile = dir / "neutral-profile.png";
  write_png(profile, render_head(head, colors, neutral, GalleryView::kProfile, size));
  written.push_back(profile);

  const int columns = 4, rows = static_cast<int>((tiles.size() + columns - 1) / columns);
  RgbImage sheet(columns * tile, rows * tile);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int ox = static_cast<int>(i % columns) * tile, oy = static_cast<int>(i / columns) * tile;
    for (int y = 0; y < tile; ++y) std::copy_n(tiles[i].at(0, y), tile * 3, sheet.at(ox, oy + y));
  }
  const auto sheet_path = dir / "contact-sheet.png";
  write_png(sheet_path, sheet);
  written.push_back(sheet_path);
  return written;
}

}  // namespace t2s
