#include "think2sing/eval/subtitle-adherence.h"

namespace t2s {

std::optional<double> SubtitleAdherence::mean_f1() const {
  double sum = 0.0;
  int regions = 0;
  for (const auto& c : counts) {
    if (c.predicted + c.truth == 0) continue;
    sum += c.f1();
    ++regions;
  }
  if (regions == 0) return std::nullopt;
  return sum / regions;
}

EventCounts SubtitleAdherence::total() const {
  EventCounts t;
  for (const auto& c : counts) t += c;
  return t;
}

SubtitleAdherence score_adherence(const std::vector<MotionSubtitle>& annotated, const std::vector<MotionSubtitle>& conditioning,
                                  double min_iou) {
  SubtitleAdherence a;
  a.counts = match_events(annotated, conditioning, min_iou);
  return a;
}

SubtitleAdherence subtitle_adherence(const HeadModel& head, const MotionSequence& motion,
                                     const std::vector<MotionSubtitle>& conditioning, const SubtitleAdherenceOptions& options) {
  const Annotation annotation = annotate_motion(head, motion, options.annotation);
  return score_adherence(annotation.subtitles(), conditioning, options.min_iou);
}

}  // namespace t2s
