#include "think2sing/render/preview-video.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "audio-track.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/core/parallel.h"
#include "think2sing/head/linear-head-model.h"
#include "think2sing/render/caption-font.h"
#include "think2sing/render/head-gallery.h"
#include "think2sing/render/mouth-light.h"
#include "think2sing/render/video-encoder.h"

namespace t2s {
namespace {

constexpr Rgb8 kCaptionText{235, 235, 235};
constexpr Rgb8 kLabelText{210, 214, 222};
// Region names in captions, one colour each (eyebrows, eyes, mouth, neck).
constexpr std::array<Rgb8, 4> kRegionColors = {Rgb8{255, 196, 92}, Rgb8{120, 210, 255}, Rgb8{255, 140, 160},
                                               Rgb8{150, 230, 140}};
constexpr float kBackdropOpacity = 0.6f;

// Text scale for a panel size: 2 at 512 px (10 x 16 px glyph cells).
int text_scale(int size) { return std::max(1, size / 256); }

void check_motion(const MotionSequence& motion, const HeadModel& head, const char* what) {
  if (motion.frames() == 0) throw UserError(std::string("render: the ") + what + " has no frames");
  if (motion.num_expressions > head.num_expressions()) {
    throw UserError("render: the " + std::string(what) + " has " + std::to_string(motion.num_expressions) +
                    " expression coefficients, head '" + head.id() + "' only " +
                    std::to_string(head.num_expressions()));
  }
  if (motion.head_model != "unknown" && motion.head_model != head.id()) {
    log_warn("render: the {} was made for head '{}', rendering it with '{}'", what, motion.head_model, head.id());
  }
}

}  // namespace

std::int64_t preview_frame_count(const MotionSequence& motion, int fps) {
  return std::max<std::int64_t>(1, std::llround(motion.duration() * fps));
}

void sample_motion(const MotionSequence& motion, double time, HeadPose& pose, std::vector<float>& expression) {
  const std::size_t frames = motion.frames(), e = motion.num_expressions;
  const double s = std::clamp(time * motion.fps, 0.0, static_cast<double>(frames - 1));
  const auto i0 = static_cast<std::size_t>(s);
  const std::size_t i1 = std::min(i0 + 1, frames - 1);
  const auto w = static_cast<float>(s - static_cast<double>(i0));
  auto lerp = [&](const std::vector<float>& v, std::size_t width, std::size_t k) {
    return (1.0f - w) * v[i0 * width + k] + w * v[i1 * width + k];
  };
  pose = HeadPose{};
  for (std::size_t k = 0; k < 3; ++k) {
    pose.global[k] = lerp(motion.global_pose, 3, k);
    pose.neck[k] = lerp(motion.neck_pose, 3, k);
    pose.jaw[k] = lerp(motion.jaw_pose, 3, k);
  }
  expression.resize(e);
  for (std::size_t k = 0; k < e; ++k) expression[k] = lerp(motion.expression, e, k);
}

std::array<const MotionSubtitle*, 4> current_subtitles(const std::vector<MotionSubtitle>& subtitles, double time) {
  std::array<const MotionSubtitle*, 4> current{};
  for (const auto& s : subtitles) {
    if (time < s.start || time >= s.end) continue;
    auto& slot = current[static_cast<std::size_t>(s.region)];
    if (!slot || s.start >= slot->start) slot = &s;
  }
  return current;
}

void draw_subtitle_captions(RgbImage& frame, const std::array<const MotionSubtitle*, 4>& current, int scale) {
  const CaptionFont font = CaptionFont::standard(scale);
  const int line = kCaptionLineHeight * scale, pad = 4 * scale, margin = 6 * scale;
  int lines = 0;
  for (const auto* s : current) lines += s ? 1 : 0;
  int y = frame.height - margin - lines * line;
  for (Region r : kAllRegions) {
    const MotionSubtitle* s = current[static_cast<std::size_t>(r)];
    if (!s) continue;
    const std::string prefix = std::string(region_name(r)) + ": ";
    const int prefix_w = font.width(prefix + "x") - font.width("x");
    const std::string text = font.fit(s->description, frame.width - 2 * margin - 2 * pad - prefix_w);
    const int w = prefix_w + font.width(text);
    const int x = (frame.width - w) / 2;
    darken_rect(frame, x - pad, y, x + w + pad, y + line, kBackdropOpacity);
    const int ty = y + scale;  // one spacing row above the glyphs
    const int tx = font.draw(frame, x, ty, prefix, kRegionColors[static_cast<std::size_t>(r)]);
    font.draw(frame, tx, ty, text, kCaptionText);
    y += line;
  }
}

void draw_panel_label(RgbImage& frame, int panel_x, int panel_width, const std::string& label, int scale) {
  if (label.empty()) return;
  const CaptionFont font = CaptionFont::standard(scale);
  const int line = kCaptionLineHeight * scale, pad = 4 * scale, margin = 6 * scale;
  const std::string text = font.fit(label, panel_width - 2 * margin - 2 * pad);
  const int x = panel_x + margin + pad, w = font.width(text);
  darken_rect(frame, x - pad, margin, x + w + pad, margin + line, kBackdropOpacity);
  font.draw(frame, x, margin + scale, text, kLabelText);
}

PreviewFrameRenderer::PreviewFrameRenderer(const HeadModel& head, const MotionSequence& motion,
                                           const PreviewVideoOptions& options)
    : head_(head),
      motion_(motion),
      options_(options),
      rasterizer_(options.size, options.size, options.supersample),
      camera_(gallery_camera(GalleryView::kFront)),
      lighting_(Lighting::studio()),
      vertices_(head.num_vertices() * 3) {
  if (const auto* linear = dynamic_cast<const LinearHeadModel*>(&head); linear && !linear->vertex_colors().empty()) {
    colors_ = linear->vertex_colors().data();
  }
}

PreviewFrameRenderer::~PreviewFrameRenderer() = default;

int PreviewFrameRenderer::width() const { return options_.compare ? 2 * options_.size : options_.size; }
int PreviewFrameRenderer::height() const { return options_.size; }

void PreviewFrameRenderer::draw_head(const MotionSequence& motion, double time, RgbImage& frame, int panel_x) {
  sample_motion(motion, time, pose_, expression_);
  head_.vertices(pose_, expression_.data(), expression_.size(), nullptr, 0, vertices_.data());
  rasterizer_.clear(kBackdropTop, kBackdropBottom);
  MeshView mesh;
  mesh.positions = vertices_.data();
  mesh.num_vertices = head_.num_vertices();
  mesh.faces = &head_.preview_faces();
  if (colors_) shade_mouth_inside(head_, vertices_.data(), colors_, shaded_colors_);
  mesh.colors = colors_ ? shaded_colors_.data() : nullptr;
  mesh.cull_back_faces = true;
  rasterizer_.draw(mesh, camera_, lighting_);
  rasterizer_.resolve_into(frame, panel_x, 0);
}

RgbImage PreviewFrameRenderer::render(std::int64_t index) {
  const double time = static_cast<double>(index) / options_.fps;
  const int scale = text_scale(options_.size);
  RgbImage frame(width(), height());
  draw_head(motion_, time, frame, 0);
  draw_panel_label(frame, 0, options_.size, options_.label, scale);
  if (options_.compare) {
    draw_head(*options_.compare, time, frame, options_.size);
    draw_panel_label(frame, options_.size, options_.size, options_.compare_label, scale);
    for (int y = 0; y < frame.height; ++y) {  // a dark seam between the panels
      for (int x = options_.size - 1; x <= options_.size; ++x) std::fill_n(frame.at(x, y), 3, std::uint8_t{12});
    }
  }
  if (!options_.subtitles.empty()) draw_subtitle_captions(frame, current_subtitles(options_.subtitles, time), scale);
  return frame;
}

namespace {

// Renders frames [0, total) on `threads` workers, at most `window` ahead of the consumer, and hands
// them to `consume` in order on the calling thread.
template <typename MakeRenderer, typename Consume>
void render_in_order(std::int64_t total, int threads, MakeRenderer make_renderer, Consume consume) {
  const std::int64_t window = 2 * threads + 2;
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::int64_t, RgbImage> ready;
  std::int64_t next_claim = 0, consumed = 0;
  bool stop = false;
  std::exception_ptr failure;

  auto worker = [&] {
    try {
      auto renderer = make_renderer();
      for (;;) {
        std::int64_t index;
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] { return stop || next_claim < consumed + window; });
          if (stop || next_claim >= total) return;
          index = next_claim++;
        }
        RgbImage frame = renderer->render(index);
        std::lock_guard lock(mutex);
        ready.emplace(index, std::move(frame));
        changed.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
      changed.notify_all();
    }
  };
  std::vector<std::thread> workers;
  auto stop_workers = [&] {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (auto& t : workers) t.join();
    workers.clear();
  };
  for (int t = 0; t < threads; ++t) workers.emplace_back(worker);
  try {
    for (std::int64_t i = 0; i < total; ++i) {
      RgbImage frame;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return failure || ready.count(i); });
        if (failure) break;
        frame = std::move(ready.at(i));
        ready.erase(i);
        consumed = i + 1;
      }
      changed.notify_all();
      consume(i, frame);
    }
  } catch (...) {
    stop_workers();
    throw;
  }
  stop_workers();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

void render_preview_video(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head,
                          const PreviewVideoOptions& options, const Progress& progress) {
  check_motion(motion, head, "motion");
  if (options.compare) check_motion(*options.compare, head, "comparison motion");
  if (options.size < 16 || options.size % 2) {
    throw UserError("render: the frame size must be even and at least 16 pixels, not " + std::to_string(options.size));
  }
  if (options.fps <= 0) throw UserError("render: the video frame rate must be positive");

  std::unique_ptr<AudioTrack> audio;
  if (!options.audio.empty()) audio = std::make_unique<AudioTrack>(options.audio);
  const std::int64_t total = preview_frame_count(motion, options.fps);
  const int threads = resolve_worker_count(options.threads);

  AtomicFile file(out);
  file.stream().close();  // libavformat writes the temporary file itself
  VideoEncoderSettings settings;
  settings.width = options.compare ? 2 * options.size : options.size;
  settings.height = options.size;
  settings.fps = options.fps;
  settings.audio_sample_rate = audio ? audio->sample_rate() : 0;
  VideoEncoder encoder(file.temp_path(), settings);

  std::vector<float> samples;
  std::int64_t audio_done = 0;
  progress(0, total, "frames");
  render_in_order(
      total, threads, [&] { return std::make_unique<PreviewFrameRenderer>(head, motion, options); },
      [&](std::int64_t i, const RgbImage& frame) {
        encoder.write_frame(frame);
        if (audio) {
          // The soundtrack up to the end of this frame, so the muxer interleaves as it goes.
          const std::int64_t until = (i + 1) * settings.audio_sample_rate / options.fps;
          audio->read(static_cast<std::size_t>(until - audio_done), samples);
          encoder.write_audio(samples.data(), samples.size());
          audio_done = until;
        }
        progress(i + 1, total, "frames");
      });
  encoder.finish();
  file.commit();
}

}  // namespace t2s
