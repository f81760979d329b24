#pragma once
// The preview video of a motion: the head rendered by our CPU rasterizer (gallery front view,
// studio light), optionally a second motion side by side, the current motion subtitle of each
// region as captions at the bottom, and the song as the soundtrack -> H.264 + AAC MP4.
//
// Frames are rendered on worker threads and streamed to the encoder in order, a few at a time, so
// memory does not grow with the length of the motion.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "think2sing/core/progress.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/render/png-writer.h"
#include "think2sing/render/rasterizer.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct PreviewVideoOptions {
  std::filesystem::path audio;                // soundtrack, trimmed/padded to the motion; empty = silent
  const MotionSequence* compare = nullptr;    // a second motion of the same head, drawn to the right
  std::vector<MotionSubtitle> subtitles;      // captions: the current subtitle of each region
  int size = 512;                             // panel width and height in pixels (even)
  int fps = 30;                               // video frame rate; motions at other rates are interpolated
  std::string label, compare_label;           // drawn at the top left of each panel; empty = none
  int threads = 0;                            // render threads; 0 = every core
  int supersample = 2;                        // rasterizer samples per pixel per axis (anti-aliasing)
};

// Writes the MP4 atomically to `out`. The video lasts the motion's duration (frames / fps, rounded
// to whole video frames); the audio is cut or padded with silence to the same length. Reports
// progress in video frames. Throws UserError for an empty motion, one with more expression
// coefficients than the head, or an odd size; the decoder's InputError for unreadable audio;
// InternalError for a libav failure.
void render_preview_video(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head,
                          const PreviewVideoOptions& options, const Progress& progress);

// Video frames of a motion at `fps`: round(duration * fps), at least 1.
std::int64_t preview_frame_count(const MotionSequence& motion, int fps);

// The motion at `time` seconds, linearly interpolated between its frames (clamped to the first and
// last): pose and expression [E].
void sample_motion(const MotionSequence& motion, double time, HeadPose& pose, std::vector<float>& expression);

// The subtitle shown for each region at `time` (start <= time < end; of overlapping ones the one
// that started last), indexed by Region; nullptr where none.
std::array<const MotionSubtitle*, 4> current_subtitles(const std::vector<MotionSubtitle>& subtitles, double time);

// Draws the captions ("region: description" lines, eyebrows to neck, bottom-centred on a dark
// backdrop) of the current subtitles into `frame`, text at `scale`.
void draw_subtitle_captions(RgbImage& frame, const std::array<const MotionSubtitle*, 4>& current, int scale);

// Draws a label at the top left of the panel [panel_x, panel_x + panel_width) (shortened to fit).
void draw_panel_label(RgbImage& frame, int panel_x, int panel_width, const std::string& label, int scale);

// Composes video frames: the heads posed at a frame's time, then labels and captions. Owns a
// rasterizer and a copy of the options: one per thread. `motion`, `head` and the options' compare
// motion must outlive it.
class PreviewFrameRenderer {
 public:
  PreviewFrameRenderer(const HeadModel& head, const MotionSequence& motion, const PreviewVideoOptions& options);
  ~PreviewFrameRenderer();
  PreviewFrameRenderer(const PreviewFrameRenderer&) = delete;
  PreviewFrameRenderer& operator=(const PreviewFrameRenderer&) = delete;

  int width() const;   // size, or 2 * size with a comparison
  int height() const;  // size
  // Frame `index` (time index / fps).
  RgbImage render(std::int64_t index);

 private:
  void draw_head(const MotionSequence& motion, double time, RgbImage& frame, int panel_x);

  const HeadModel& head_;
  const MotionSequence& motion_;
  const PreviewVideoOptions options_;
  const float* colors_ = nullptr;
  Rasterizer rasterizer_;
  Camera camera_;
  Lighting lighting_;
  HeadPose pose_;
  std::vector<float> expression_, vertices_, shaded_colors_;
};

}  // namespace t2s
