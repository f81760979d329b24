// The ICT head as the renderer shows it: teeth and tongue show when the jaw opens, in their colours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "think2sing/head/ict-head.h"
#include "think2sing/render/head-gallery.h"
#include "think2sing/render/mouth-light.h"
#include "think2sing/render/preview-video.h"

namespace t2s {
namespace {

GalleryPose pose(const std::string& name, std::vector<std::pair<std::string, float>> weights) {
  return GalleryPose{name, std::move(weights), HeadPose{}};
}

// Colours marking one part pure green and everything else grey: which pixels show that part.
std::vector<float> marker_colors(HeadPart part) {
  const auto& parts = ict_head_parts();
  std::vector<float> c(parts.size() * 3, 0.4f);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == part) c[i * 3] = 0.0f, c[i * 3 + 1] = 1.0f, c[i * 3 + 2] = 0.0f;
  }
  return c;
}

std::vector<std::pair<int, int>> marked_pixels(const RgbImage& img) {
  std::vector<std::pair<int, int>> out;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[1] > 120 && p[1] > 2 * p[0] && p[1] > 2 * p[2]) out.emplace_back(x, y);
    }
  }
  return out;
}

TEST(IctHeadRender, TeethAndTongueShowWhenTheJawOpensAndLookTheirPart) {
  const auto head = make_ict_head();
  const GalleryPose rest = pose("rest", {});
  const GalleryPose open = pose("a", {{"jawOpen", 0.75f}, {"mouthUpperUpLeft", 0.15f}, {"mouthUpperUpRight", 0.15f}});
  constexpr int kSize = 512;
  const RgbImage shaded = render_head(*head, head->vertex_colors(), open, GalleryView::kFront, kSize);

  const auto teeth_rest = marked_pixels(render_head(*head, marker_colors(HeadPart::kTeeth), rest, GalleryView::kFront, kSize));
  const auto teeth_open = marked_pixels(render_head(*head, marker_colors(HeadPart::kTeeth), open, GalleryView::kFront, kSize));
  const auto tongue_open = marked_pixels(render_head(*head, marker_colors(HeadPart::kGumsTongue), open, GalleryView::kFront, kSize));
  // At rest the scan's lips part by a hair: a line of teeth at most; open, the upper and the lower
  // teeth show, far apart.
  auto rows = [](const std::vector<std::pair<int, int>>& px) {
    int lo = 1 << 30, hi = -1;
    for (const auto& xy : px) lo = std::min(lo, xy.second), hi = std::max(hi, xy.second);
    return hi < 0 ? 0 : hi - lo + 1;
  };
  EXPECT_LE(rows(teeth_rest), 3) << "the lips at rest hide the teeth";
  EXPECT_GT(teeth_open.size(), 40u) << "teeth show inside the open mouth";
  EXPECT_GE(rows(teeth_open), 20) << "upper and lower teeth";
  EXPECT_GT(tongue_open.size(), 400u) << "the tongue shows inside the open mouth";

  // Where the teeth show, the head's own colours make them teeth-coloured: nearly grey (darker the
  // deeper in the mouth), the front ones light; the tongue beside them is red.
  int grey = 0, lightest = 0;
  for (const auto& [x, y] : teeth_open) {
    const std::uint8_t* p = shaded.at(x, y);
    const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
    grey += hi - lo < 0.2 * hi;
    lightest = std::max(lightest, lo);
  }
  EXPECT_GT(grey, static_cast<int>(teeth_open.size()) * 3 / 4) << grey << " of " << teeth_open.size();
  EXPECT_GT(lightest, 170);
  int red = 0;
  for (const auto& [x, y] : tongue_open) {
    const std::uint8_t* p = shaded.at(x, y);
    red += p[0] > p[1] + 25 && p[0] > p[2] + 25;
  }
  EXPECT_GT(red, static_cast<int>(tongue_open.size()) * 9 / 10);
}

// The inside of the mouth is lit by how far the lips open (render/mouth-light.h): the teeth seen
// through an /u/'s small opening sit in shade, through an /a/ they are lit (before, the /u/ showed
// them as bright as the /a/).
TEST(IctHeadRender, TeethInASmallOpeningSitInTheMouthsShade) {
  const auto head = make_ict_head();
  const auto poses = gallery_poses(*head);
  auto named = [&](const std::string& name) {
    return *std::find_if(poses.begin(), poses.end(), [&](const GalleryPose& p) { return p.name == name; });
  };
  auto mean_teeth_luma = [&](const GalleryPose& p) {
    const RgbImage shaded = render_head(*head, head->vertex_colors(), p, GalleryView::kFront, 512);
    const auto teeth = marked_pixels(render_head(*head, marker_colors(HeadPart::kTeeth), p, GalleryView::kFront, 512));
    double sum = 0.0;
    for (const auto& [x, y] : teeth) {
      const std::uint8_t* px = shaded.at(x, y);
      sum += 0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2];
    }
    EXPECT_GT(teeth.size(), 30u) << p.name << ": teeth show";
    return teeth.empty() ? 0.0 : sum / static_cast<double>(teeth.size());
  };
  const double u = mean_teeth_luma(named("u")), a = mean_teeth_luma(named("a"));
  EXPECT_GT(a, 120.0) << "lit through an /a/";
  EXPECT_LT(u, 0.7 * a) << "in shade through an /u/";

  // the light itself: the floor with the lips together, 1 wide open, rising in between
  EXPECT_FLOAT_EQ(mouth_light(0.0f), kMouthShadeFloor);
  EXPECT_FLOAT_EQ(mouth_light(12e-4f), 1.0f);
  for (float area = 0.0f; area < 12e-4f; area += 1e-4f) EXPECT_LE(mouth_light(area), mouth_light(area + 1e-4f));
}

// The preview video draws the head's lighter faces (HeadModel::preview_faces): a frame of it looks
// like the full mesh drawn the same way, at rest and with the mouth open and smiling.
TEST(IctHeadRender, ThePreviewsLighterMeshLooksLikeTheFullOne) {
  const auto head = make_ict_head();
  ASSERT_LT(head->preview_faces().size(), head->faces().size());
  const auto& names = head->expression_names();
  for (const auto& weights : std::vector<std::vector<std::pair<std::string, float>>>{
           {}, {{"jawOpen", 0.6f}, {"mouthSmileLeft", 0.5f}, {"mouthSmileRight", 0.5f}, {"browInnerUp", 0.6f}}}) {
    std::vector<float> psi(head->num_expressions(), 0.0f);
    for (const auto& [name, w] : weights) psi[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())] = w;
    std::vector<float> v(head->num_vertices() * 3);
    head->vertices(HeadPose{}, psi.data(), psi.size(), nullptr, 0, v.data());
    auto draw = [&](const std::vector<std::array<int, 3>>& faces) {
      Rasterizer r(512, 512, 2);
      r.clear(kBackdropTop, kBackdropBottom);
      MeshView mesh;
      mesh.positions = v.data();
      mesh.num_vertices = head->num_vertices();
      mesh.faces = &faces;
      mesh.colors = head->vertex_colors().data();
      mesh.cull_back_faces = true;
      r.draw(mesh, gallery_camera(GalleryView::kFront), Lighting::studio());
      return r.resolve();
    };
    const RgbImage full = draw(head->faces()), lite = draw(head->preview_faces());
    Rasterizer empty(512, 512, 2);
    empty.clear(kBackdropTop, kBackdropBottom);
    const RgbImage backdrop = empty.resolve();
    // over the pixels the head covers in either frame
    double se = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < full.pixels.size(); p += 3) {
      if (std::equal(full.pixels.begin() + p, full.pixels.begin() + p + 3, backdrop.pixels.begin() + p) &&
          std::equal(lite.pixels.begin() + p, lite.pixels.begin() + p + 3, backdrop.pixels.begin() + p)) {
        continue;
      }
      ++n;
      for (std::size_t k = p; k < p + 3; ++k) se += std::pow(double(full.pixels[k]) - double(lite.pixels[k]), 2);
    }
    ASSERT_GT(n, 50000u) << "the head fills a good part of the frame";
    const double psnr = 10.0 * std::log10(255.0 * 255.0 / (se / (3.0 * static_cast<double>(n))));
    EXPECT_GT(psnr, 37.0) << weights.size() << " weights";
  }
}

}  // namespace
}  // namespace t2s
