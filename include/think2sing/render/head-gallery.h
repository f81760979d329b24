#pragma once
// A gallery of stills of a head model: front and three-quarter views at neutral and at a few
// expressions, plus one contact sheet, so a person can look at the geometry.
#include <filesystem>
#include <string>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/render/png-writer.h"

namespace t2s {

struct GalleryPose {
  std::string name;                                    // file stem, e.g. "smile"
  std::vector<std::pair<std::string, float>> weights;  // expression name -> weight
  HeadPose pose;
};

// The poses shown: neutral, smile, brows up, blink, jaw open, frown, pucker, head turned. Poses
// that need named expressions are left out for a head without expression names (FLAME).
std::vector<GalleryPose> gallery_poses(const HeadModel& head);

enum class GalleryView { kFront, kThreeQuarter, kProfile };

// Renders one still, `size` x `size` pixels. `colors` is per-vertex albedo [V * 3] or empty.
RgbImage render_head(const HeadModel& head, const std::vector<float>& colors, const GalleryPose& pose, GalleryView view,
                     int size);

// Writes <pose>-front.png and <pose>-34.png for every pose, neutral-profile.png, and
// contact-sheet.png (all front and 3/4 views, tiles of 3/8 size) into `dir` (created if missing).
// Returns the paths written, in order.
std::vector<std::filesystem::path> write_head_gallery(const HeadModel& head, const std::vector<float>& colors,
                                                      const std::filesystem::path& dir, int size);

}  // namespace t2s
