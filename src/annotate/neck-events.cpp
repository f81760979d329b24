// Neck pose: rotations about the three axes, excursions under 10 degrees and actions under 0.5 s
// dropped, alternating left/right excursions merged into "sways to the rhythm".
#include <algorithm>
#include <cmath>

#include "event-detectors.h"

namespace t2s::annotate_detail {
namespace {

struct Excursion {
  int axis;     // 0 pitch (x), 1 yaw (y), 2 roll (z)
  int begin, end;
  int sign;     // +1 / -1 relative to the baseline
  double peak;  // degrees, absolute
};

float median(std::vector<float> v) {
  if (v.empty()) return 0.0f;
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Sign conventions (FLAME axes: x to the singer's left, y up, z forward; right-hand rotations):
//   +pitch (about x) tips the head forward = down;  +yaw (about y) turns the face to the singer's
//   left;  +roll (about z) tilts the top of the head to the singer's right.
MotionKind kind_for(int axis, int sign) {
  if (axis == 0) return sign > 0 ? MotionKind::kHeadDown : MotionKind::kHeadUp;
  if (axis == 1) return sign > 0 ? MotionKind::kTurnLeft : MotionKind::kTurnRight;
  return sign > 0 ? MotionKind::kTiltRight : MotionKind::kTiltLeft;
}

}  // namespace

std::vector<FrameEvent> detect_neck_events(const std::vector<float>& rot, double fps, const AnnotationOptions& o) {
  const int n = static_cast<int>(rot.size() / 3);
  std::vector<Excursion> excursions;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float> a(n);
    for (int t = 0; t < n; ++t) a[t] = rot[3 * t + axis];
    const float base = median(a);
    for (int t = 0; t < n;) {
      float d = a[t] - base;
      if (std::abs(d) <= o.neck_onset_degrees) {
        ++t;
        continue;
      }
      int sign = d > 0 ? 1 : -1;
      int u = t;
      double peak = std::abs(d);
      while (u + 1 < n && (a[u + 1] - base) * sign > o.neck_onset_degrees) {
        ++u;
        peak = std::max(peak, static_cast<double>(std::abs(a[u] - base)));
      }
      if (peak >= o.neck_min_degrees) excursions.push_back({axis, t, u, sign, peak});
      t = u + 1;
    }
  }
  // Alternating excursions on yaw or roll close together -> one sway.
  std::vector<FrameEvent> actions;
  const int max_gap = static_cast<int>(std::lround(o.sway_max_gap_seconds * fps));
  std::vector<bool> used(excursions.size(), false);
  for (int axis : {1, 2}) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < excursions.size(); ++i)
      if (excursions[i].axis == axis) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return excursions[a].begin < excursions[b].begin; });
    for (std::size_t s = 0; s < idx.size();) {
      std::size_t e = s;
      while (e + 1 < idx.size() && excursions[idx[e + 1]].sign != excursions[idx[e]].sign &&
             excursions[idx[e + 1]].begin - excursions[idx[e]].end <= max_gap) {
        ++e;
      }
      if (static_cast<int>(e - s + 1) >= o.sway_min_excursions) {
        FrameEvent ev;
        ev.begin = excursions[idx[s]].begin;
        ev.end = excursions[idx[e]].end;
        ev.meaning.region = Region::kNeck;
        ev.meaning.kinds = {MotionKind::kSway};
        double peak = 0;
        for (std::size_t k = s; k <= e; ++k) {
          used[idx[k]] = true;
          peak = std::max(peak, excursions[idx[k]].peak);
        }
        ev.measurements["axis"] = axis;
        ev.measurements["excursions"] = static_cast<double>(e - s + 1);
        ev.measurements["peak_degrees"] = peak;
        ev.measurements["rate_hz"] = (e - s + 1) * 0.5 * fps / std::max(1, ev.end - ev.begin);
        actions.push_back(std::move(ev));
      }
      s = e + 1;
    }
  }
  const int min_frames = static_cast<int>(std::ceil(o.min_action_seconds * fps - 1e-9));
  for (std::size_t i = 0; i < excursions.size(); ++i) {
    const auto& x = excursions[i];
    if (used[i] || x.end - x.begin + 1 < min_frames) continue;
    FrameEvent ev;
    ev.begin = x.begin;
    ev.end = x.end;
    ev.meaning.region = Region::kNeck;
    ev.meaning.kinds = {kind_for(x.axis, x.sign)};
    ev.measurements["axis"] = x.axis;
    ev.measurements["peak_degrees"] = x.peak;
    actions.push_back(std::move(ev));
  }
  // Simultaneous actions on different axes share one subtitle ("sways to the rhythm, tilts left");
  // simultaneous means overlapping for at least half of the shorter one. A transition is not: a
  // tilt at one line's end that the next line's sway overlaps by a few tenths of a second gives
  // two subtitles, not one compound claiming the tilt over the whole sway (in the corpus the
  // overlaps of cross-axis pairs fall in two groups, under 0.3 and over 0.6 of the shorter
  // action). An action that does not join the current subtitle ends it where the new action
  // starts (one region, one event at a time).
  auto axis_of = [](MotionKind k) {
    switch (k) {
      case MotionKind::kHeadUp:
      case MotionKind::kHeadDown: return 0;
      case MotionKind::kTiltLeft:
      case MotionKind::kTiltRight: return 2;
      default: return 1;
    }
  };
  auto uses_axis = [&](const FrameEvent& e, int axis) {  // a sway counts as the yaw axis
    return std::any_of(e.meaning.kinds.begin(), e.meaning.kinds.end(), [&](MotionKind k) { return axis_of(k) == axis; });
  };
  std::sort(actions.begin(), actions.end(), [](const auto& a, const auto& b) { return a.begin < b.begin; });
  std::vector<FrameEvent> merged;
  for (auto& a : actions) {
    if (!merged.empty() && a.begin <= merged.back().end) {
      auto& m = merged.back();
      const int axis = axis_of(a.meaning.kinds.front());
      const int overlap = std::min(m.end, a.end) - a.begin + 1;
      const int shorter = std::min(m.end - m.begin + 1, a.end - a.begin + 1);
      if (!uses_axis(m, axis) && 2 * overlap >= shorter) {
        m.end = std::max(m.end, a.end);
        m.meaning.kinds.push_back(a.meaning.kinds.front());
        m.measurements["peak_degrees"] = std::max(m.measurements["peak_degrees"], a.measurements["peak_degrees"]);
        continue;
      }
      m.end = a.begin - 1;
      if (m.end - m.begin + 1 < min_frames) merged.pop_back();
    }
    merged.push_back(std::move(a));
  }
  for (auto& m : merged) {
    std::stable_sort(m.meaning.kinds.begin(), m.meaning.kinds.end(), [&](auto a, auto b) { return axis_of(a) < axis_of(b); });
    m.strength = m.end - m.begin;
  }
  return merged;
}

}  // namespace t2s::annotate_detail
