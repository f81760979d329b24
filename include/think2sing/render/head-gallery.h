#pragma once
// A gallery of stills of a head model: front and three-quarter views at neutral and at a few
// expressions, plus one contact sheet, so a person can look at the geometry.
#include <filesystem>
#include <string>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/render/png-writer.h"
#include "think2sing/render/rasterizer.h"

namespace t2s {

struct GalleryPose {
  std::string name;                                    // file stem, e.g. "smile"
  std::vector<std::pair<std::string, float>> weights;  // expression name -> weight
  HeadPose pose;
};

// The poses shown: neutral, the vowels /a/ and /u/ and the closed /m/, smile, brows up, blink, jaw
// open, frown, pucker, tongue out, head turned. The jaw opens by the head's jawOpen blendshape
// (the ICT head) or its jaw joint (t2s-head-v1, FLAME). Poses that need named expressions the head
// lacks are left out (FLAME has none; t2s-head-v1 no tongue).
std::vector<GalleryPose> gallery_poses(const HeadModel& head);

enum class GalleryView { kFront, kThreeQuarter, kProfile };

// The camera of a view: frames the built-in head's 0.33 m from the neck base to the top of the
// skull (the preview video uses the front view).
Camera gallery_camera(GalleryView view);

// The studio backdrop behind every still and video frame: a vertical gradient, linear RGB.
inline constexpr Vec3f kBackdropTop{0.30f, 0.32f, 0.36f};
inline constexpr Vec3f kBackdropBottom{0.07f, 0.075f, 0.085f};

// Renders one still, `size` x `size` pixels. `colors` is per-vertex albedo [V * 3] or empty.
RgbImage render_head(const HeadModel& head, const std::vector<float>& colors, const GalleryPose& pose, GalleryView view,
                     int size);

// Writes <pose>-front.png and <pose>-34.png for every pose, neutral-profile.png, and
// contact-sheet.png (all front and 3/4 views, tiles of 3/8 size) into `dir` (created if missing).
// Returns the paths written, in order.
std::vector<std::filesystem::path> write_head_gallery(const HeadModel& head, const std::vector<float>& colors,
                                                      const std::filesystem::path& dir, int size);

}  // namespace t2s
