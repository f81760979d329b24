// Composition of preview frames (heads, labels, captions), motion sampling, subtitle lookup, and
// the whole video written atomically.
#include <gtest/gtest.h>

#include <cmath>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/render/head-gallery.h"
#include "think2sing/render/preview-video.h"
#include "think2sing/render/rasterizer.h"

namespace t2s {
namespace {

const HeadModel& head() { return *load_head_model("t2s-head-v1"); }

MotionSequence jaw_motion(std::size_t frames, float fps) {
  auto m = MotionSequence::zeros(frames, head().num_expressions(), fps, head().id());
  m.expression_names = head().expression_names();
  for (std::size_t t = 0; t < frames; ++t) m.jaw_pose[t * 3] = 0.3f * static_cast<float>(t) / static_cast<float>(frames);
  return m;
}

MotionSubtitle subtitle(double start, double end, Region region, std::string text) {
  MotionSubtitle s;
  s.start = start;
  s.end = end;
  s.region = region;
  s.description = std::move(text);
  return s;
}

// Pixels (of rows [y0, y1)) that differ by more than `tol` in some channel.
int differing(const RgbImage& a, const RgbImage& b, int y0, int y1, int tol = 2) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        if (std::abs(a.at(x, y)[k] - b.at(x, y)[k]) > tol) {
          ++n;
          break;
        }
      }
    }
  }
  return n;
}

TEST(PreviewVideo, SampleMotionInterpolatesBetweenFrames) {
  auto m = jaw_motion(4, 60.0f);
  m.expression[1 * m.num_expressions + 5] = 1.0f;
  HeadPose pose;
  std::vector<float> psi;
  sample_motion(m, 1.5 / 60.0, pose, psi);
  EXPECT_FLOAT_EQ(pose.jaw[0], 0.5f * (0.075f + 0.15f));
  ASSERT_EQ(psi.size(), m.num_expressions);
  EXPECT_FLOAT_EQ(psi[5], 0.5f);
  sample_motion(m, 10.0, pose, psi);  // past the end: the last frame
  EXPECT_FLOAT_EQ(pose.jaw[0], 0.225f);
  sample_motion(m, -1.0, pose, psi);
  EXPECT_FLOAT_EQ(pose.jaw[0], 0.0f);
  EXPECT_EQ(preview_frame_count(m, 30), 2);
  EXPECT_EQ(preview_frame_count(jaw_motion(90, 30.0f), 30), 90);
  EXPECT_EQ(preview_frame_count(jaw_motion(250, 25.0f), 30), 300);
}

TEST(PreviewVideo, CurrentSubtitlesPerRegion) {
  const std::vector<MotionSubtitle> subs = {subtitle(0.0, 2.0, Region::kMouth, "open wide"),
                                            subtitle(1.0, 3.0, Region::kMouth, "smile"),
                                            subtitle(0.5, 1.5, Region::kEyebrows, "raise")};
  auto at = [&](double t) { return current_subtitles(subs, t); };
  EXPECT_EQ(at(0.2)[static_cast<int>(Region::kMouth)], &subs[0]);
  EXPECT_EQ(at(0.2)[static_cast<int>(Region::kEyebrows)], nullptr);
  EXPECT_EQ(at(1.2)[static_cast<int>(Region::kMouth)], &subs[1]);  // the later start wins an overlap
  EXPECT_EQ(at(1.2)[static_cast<int>(Region::kEyebrows)], &subs[2]);
  EXPECT_EQ(at(1.5)[static_cast<int>(Region::kEyebrows)], nullptr);  // end is exclusive
  EXPECT_EQ(at(3.0)[static_cast<int>(Region::kMouth)], nullptr);
  EXPECT_EQ(at(0.7)[static_cast<int>(Region::kNeck)], nullptr);
}

TEST(PreviewVideo, FrameShowsTheHeadAndCaptionsOnlyAtTheBottom) {
  const auto motion = jaw_motion(30, 30.0f);
  PreviewVideoOptions plain;
  plain.size = 128;
  PreviewVideoOptions captioned = plain;
  captioned.subtitles = {subtitle(0.0, 1.0, Region::kMouth, "open wide"), subtitle(0.0, 0.5, Region::kNeck, "nod")};
  PreviewFrameRenderer a(head(), motion, plain), b(head(), motion, captioned);
  ASSERT_EQ(a.width(), 128);
  ASSERT_EQ(a.height(), 128);
  const RgbImage fa = a.render(0), fb = b.render(0);
  // The head: the centre differs from the backdrop at the edge of the same row.
  int centre = 0;
  for (int x = 48; x < 80; ++x) centre += std::abs(fa.at(x, 50)[0] - fa.at(1, 50)[0]);
  EXPECT_GT(centre / 32, 20);
  // Two caption lines at scale 1 (10 px each, 6 px margin): rows [102, 122).
  EXPECT_EQ(differing(fa, fb, 0, 102), 0);
  EXPECT_GT(differing(fa, fb, 102, 122), 150);
  EXPECT_EQ(differing(fa, fb, 122, 128), 0);
  // Bright text pixels inside the caption band.
  int bright = 0;
  for (int y = 102; y < 122; ++y) {
    for (int x = 0; x < 128; ++x) bright += fb.at(x, y)[0] > 200 && fb.at(x, y)[1] > 200 && fb.at(x, y)[2] > 200;
  }
  EXPECT_GT(bright, 40);
  // At 0.6 s only the mouth caption is left: one line, rows [112, 122).
  const RgbImage later_a = a.render(18), later_b = b.render(18);
  EXPECT_EQ(differing(later_a, later_b, 0, 112), 0);
  EXPECT_GT(differing(later_a, later_b, 112, 122), 50);
}

TEST(PreviewVideo, ComparisonDoublesTheWidthAndLabelsEachPanel) {
  const auto motion = jaw_motion(30, 30.0f);
  auto other = jaw_motion(10, 30.0f);
  for (std::size_t t = 0; t < other.frames(); ++t) other.neck_pose[t * 3 + 1] = 0.5f;  // turned
  PreviewVideoOptions o;
  o.size = 128;
  o.compare = &other;
  PreviewFrameRenderer unlabelled(head(), motion, o);
  o.label = "ours";
  o.compare_label = "reference";
  PreviewFrameRenderer r(head(), motion, o);
  ASSERT_EQ(r.width(), 256);
  ASSERT_EQ(r.height(), 128);
  const RgbImage f = r.render(20), g = unlabelled.render(20);  // past the comparison's end: its last frame
  EXPECT_GT(differing(f, g, 6, 16), 100);  // the label rows
  EXPECT_EQ(differing(f, g, 16, 128), 0);
  // Left and right panels show different poses.
  int diff = 0;
  for (int y = 20; y < 110; ++y) {
    for (int x = 0; x < 126; ++x) diff += std::abs(f.at(x, y)[0] - f.at(x + 128, y)[0]) > 10;
  }
  EXPECT_GT(diff, 500);
}

TEST(PreviewVideo, WritesAtomicallyAndReportsFrames) {
  const auto dir = test::scratch_dir("preview-video");
  const auto motion = jaw_motion(12, 24.0f);  // 0.5 s -> 15 frames at 30 fps
  std::vector<float> tone(8000);
  for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = 0.2f * static_cast<float>(std::sin(0.1 * i));
  write_wav(dir / "tone.wav", tone, 16000);
  PreviewVideoOptions o;
  o.size = 64;
  o.audio = dir / "tone.wav";
  o.threads = 2;
  std::vector<std::int64_t> steps;
  render_preview_video(dir / "out.mp4", motion, head(), o,
                       Progress([&](std::int64_t step, std::int64_t total, std::string_view) {
                         EXPECT_EQ(total, 15);
                         steps.push_back(step);
                       }));
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(steps.back(), 15);
  EXPECT_TRUE(std::is_sorted(steps.begin(), steps.end()));
  EXPECT_GT(std::filesystem::file_size(dir / "out.mp4"), 1000u);
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.path().filename() != "tone.wav";
  EXPECT_EQ(entries, 1u);  // no temporary file left behind
}

TEST(PreviewVideo, BadInputsAreUserErrorsAndWriteNothing) {
  const auto dir = test::scratch_dir("preview-video-errors");
  const auto motion = jaw_motion(6, 30.0f);
  PreviewVideoOptions o;
  o.size = 64;
  test::write_file(dir / "noise.wav", "RIFF but not really a wave file at all");
  o.audio = dir / "noise.wav";
  EXPECT_THROW(render_preview_video(dir / "a.mp4", motion, head(), o, {}), InputError);
  o.audio.clear();
  o.size = 65;
  EXPECT_THROW(render_preview_video(dir / "b.mp4", motion, head(), o, {}), UserError);
  o.size = 64;
  auto wide = motion;
  wide.num_expressions = head().num_expressions() + 1;
  wide.expression.assign(wide.frames() * wide.num_expressions, 0.0f);
  EXPECT_THROW(render_preview_video(dir / "c.mp4", wide, head(), o, {}), UserError);
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.path().filename() != "noise.wav";
  EXPECT_EQ(entries, 0u);
}

TEST(Rasterizer, EncodesSrgbExactlyAndResolvesIntoARectangle) {
  auto srgb8 = [](float v) {
    const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<int>(std::lround(255.0f * std::clamp(s, 0.0f, 1.0f)));
  };
  for (int i = 0; i <= 1000; ++i) {
    const float v = static_cast<float>(i) / 997.0f;
    Rasterizer r(2, 2, 1);
    r.clear({v, v, v}, {v, v, v});
    EXPECT_EQ(r.resolve().at(1, 1)[0], srgb8(v)) << v;
  }
  Rasterizer r(4, 4, 2);
  r.clear(kBackdropTop, kBackdropBottom);
  const RgbImage whole = r.resolve();
  RgbImage canvas(6, 5);
  r.resolve_into(canvas, 3, 2);  // clipped to 3 x 3
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(canvas.at(3 + x, 2 + y)[k], whole.at(x, y)[k]);
    }
  }
  EXPECT_EQ(canvas.at(2, 2)[0], 0);
}

// A flat square facing an orthographic camera, drawn into 16 x 16 pixels with 2 x 2 samples:
// pixels inside are the square's colour, pixels outside the backdrop, a pixel its edge crosses a
// mix; one draw per clear, and a frame drawn again after clear() is the same as the first (the
// per-sample buffers went back to empty).
TEST(Rasterizer, MultisamplesEdgesAndRestartsCleanAfterClear) {
  const std::vector<float> positions = {-0.0325f, -0.2f, 0.0f, 0.2f, -0.2f, 0.0f, 0.2f, 0.2f, 0.0f, -0.0325f, 0.2f, 0.0f};
  const std::vector<std::array<int, 3>> faces = {{0, 1, 2}, {0, 2, 3}};
  MeshView mesh;
  mesh.positions = positions.data();
  mesh.num_vertices = 4;
  mesh.faces = &faces;
  mesh.uniform_color = {0.9f, 0.9f, 0.9f};
  Camera camera;
  camera.fov_y_degrees = 0.0f;  // orthographic, 0.3 m tall: 16 px = 0.3 m
  camera.ortho_height = 0.3f;
  Lighting light;
  light.lights = {{{0.0f, 0.0f, 1.0f}, {1.0f, 1.0f, 1.0f}}};
  light.ambient = {0.0f, 0.0f, 0.0f};
  light.specular = 0.0f;
  const Vec3f dark{0.0f, 0.0f, 0.0f};
  Rasterizer r(16, 16, 2);
  r.clear(dark, dark);
  r.draw(mesh, camera, light);
  EXPECT_THROW(r.draw(mesh, camera, light), InternalError);
  const RgbImage first = r.resolve();
  // The visible x is [-0.15, 0.15] m; the square's left edge at -0.0325 m falls at pixel
  // 8 * (1 - 0.0325 / 0.15) = 6.27: pixel 5 is backdrop, pixel 6 is crossed (its samples at 6.25
  // out, 6.75 in: half covered), pixels 7 on inside.
  const int y = 8;
  EXPECT_EQ(first.at(5, y)[0], 0);
  EXPECT_GT(first.at(6, y)[0], 100);
  EXPECT_LT(first.at(6, y)[0], first.at(7, y)[0] - 20);
  EXPECT_EQ(first.at(7, y)[0], first.at(12, y)[0]);
  r.clear(dark, dark);
  EXPECT_EQ(r.resolve().at(7, y)[0], 0);  // cleared: the backdrop again
  r.draw(mesh, camera, light);
  EXPECT_EQ(r.resolve().pixels, first.pixels);
}

}  // namespace
}  // namespace t2s
