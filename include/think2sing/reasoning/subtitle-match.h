#pragma once
// Event-level agreement of generated motion subtitles with ground truth (the acceptance
// metric for Sing-CoT): per region, a generated event matches a ground-truth event when their
// temporal IoU is at least `min_iou` and parse_meaning gives the same meaning; matching is
// one-to-one, greedy by IoU. Thread-safe (pure).
#include <array>
#include <vector>

#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct EventCounts {
  int predicted = 0, truth = 0, matched = 0;
  double precision() const { return predicted ? static_cast<double>(matched) / predicted : 0.0; }
  double recall() const { return truth ? static_cast<double>(matched) / truth : 0.0; }
  double f1() const { return predicted + truth ? 2.0 * matched / (predicted + truth) : 0.0; }
  EventCounts& operator+=(const EventCounts& o) {
    predicted += o.predicted, truth += o.truth, matched += o.matched;
    return *this;
  }
};

double temporal_iou(const MotionSubtitle& a, const MotionSubtitle& b);

// Counts per region (kAllRegions order).
std::array<EventCounts, 4> match_events(const std::vector<MotionSubtitle>& predicted, const std::vector<MotionSubtitle>& truth,
                                        double min_iou = 0.3);

}  // namespace t2s
