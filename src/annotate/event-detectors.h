#pragma once
// Internal to annotate/: one detector per region family. Frames at `fps`; results are frame
// intervals [begin, end] with the meaning and the measurements that justify them.
#include <map>
#include <string>
#include <vector>

#include "think2sing/annotate/annotator.h"
#include "think2sing/annotate/face-signals.h"

namespace t2s::annotate_detail {

struct FrameEvent {
  int begin = 0;  // frame
  int end = 0;    // frame (inclusive)
  MotionMeaning meaning;
  double strength = 0.0;  // for resolving overlaps: larger wins
  std::map<std::string, double> measurements;
};

// Gaussian smoothing (sigma in frames; 0 = copy).
std::vector<float> smooth(const std::vector<float>& x, double sigma);

// Eyebrows/mouth: the supplementary's four steps on one AU curve with the region velocity curve.
std::vector<FrameEvent> detect_expression_events(const std::vector<float>& velocity, const std::vector<float>& au,
                                                 Region region, MotionKind kind, const AnnotationOptions& options);

std::vector<FrameEvent> detect_eye_events(const FaceSignals& signals, double fps, const AnnotationOptions& options);

// rotation_deg: [T * 3] head rotation (pitch about x, yaw about y, roll about z) in degrees.
std::vector<FrameEvent> detect_neck_events(const std::vector<float>& rotation_deg, double fps,
                                           const AnnotationOptions& options);

// Within one region, the stronger of overlapping events keeps its frames; a weaker one keeps the longest run of
// frames it has to itself when that is at least half of it (a smile rising while a frown lets go), else it goes.
// A trimmed event records "trimmed_frames"; the caller re-checks the minimum duration.
std::vector<FrameEvent> resolve_overlaps(std::vector<FrameEvent> events);

}  // namespace t2s::annotate_detail
