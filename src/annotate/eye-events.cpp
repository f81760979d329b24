// Eyes: eyelid openness against neutral; widen / squint / close; blinks (< 0.5 s) dropped.
#include <algorithm>
#include <cmath>

#include "event-detectors.h"

namespace t2s::annotate_detail {
namespace {

enum class EyeState { kNeutral, kWiden, kSquint, kClose };

MotionKind kind_of(EyeState s) {
  return s == EyeState::kWiden ? MotionKind::kEyeWiden : s == EyeState::kSquint ? MotionKind::kEyeSquint : MotionKind::kEyeClose;
}

}  // namespace

std::vector<FrameEvent> detect_eye_events(const FaceSignals& s, double fps, const AnnotationOptions& o) {
  const int n = static_cast<int>(s.frames);
  // The paper's thresholds are for a 9.5 mm neutral gap; scale them to this head's neutral gap.
  const double scale = s.neutral_eye_gap_mm > 0 ? s.neutral_eye_gap_mm / 9.5 : 1.0;
  const double widen = s.neutral_eye_gap_mm + o.eye_widen_margin_mm * scale;
  const double squint = o.eye_squint_max_mm * scale;
  const double close = o.eye_close_max_mm * scale;
  std::vector<EyeState> state(n);
  for (int t = 0; t < n; ++t) {
    double g = s.eye_gap_mm[t];
    state[t] = g > widen ? EyeState::kWiden : g < close ? EyeState::kClose : g < squint ? EyeState::kSquint : EyeState::kNeutral;
  }
  const int min_frames = static_cast<int>(std::ceil(o.min_action_seconds * fps - 1e-9));
  std::vector<FrameEvent> events;
  for (int t = 0; t < n;) {
    int u = t;
    while (u + 1 < n && state[u + 1] == state[t]) ++u;
    if (state[t] != EyeState::kNeutral && u - t + 1 >= min_frames) {
      FrameEvent e;
      e.begin = t;
      e.end = u;
      e.meaning.region = Region::kEyes;
      e.meaning.kinds = {kind_of(state[t])};
      double sum = 0, lo = 1e9, hi = -1e9;
      for (int k = t; k <= u; ++k) {
        sum += s.eye_gap_mm[k];
        lo = std::min<double>(lo, s.eye_gap_mm[k]);
        hi = std::max<double>(hi, s.eye_gap_mm[k]);
      }
      e.strength = u - t + 1;
      e.measurements["mean_gap_mm"] = sum / (u - t + 1);
      e.measurements["min_gap_mm"] = lo;
      e.measurements["max_gap_mm"] = hi;
      e.measurements["neutral_gap_mm"] = s.neutral_eye_gap_mm;
      events.push_back(std::move(e));
    }
    t = u + 1;
  }
  return events;
}

}  // namespace t2s::annotate_detail
