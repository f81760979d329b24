// Eyebrows and mouth: supplementary §Motion Subtitle Annotation, steps 1-4.
#include <algorithm>
#include <cmath>

#include "event-detectors.h"

namespace t2s::annotate_detail {

std::vector<float> smooth(const std::vector<float>& x, double sigma) {
  if (sigma <= 0.0 || x.size() < 3) return x;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<float> y(x.size());
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    double acc = 0.0, wsum = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      int j = std::clamp(i + k, 0, n - 1);
      acc += kernel[k + radius] * x[j];
      wsum += kernel[k + radius];
    }
    y[i] = static_cast<float>(acc / wsum);
  }
  return y;
}

namespace {

// Step 1: candidate boundaries = local minima of the velocity curve, plus both clip ends.
std::vector<int> velocity_minima(const std::vector<float>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<int> m{0};
  for (int i = 1; i + 1 < n; ++i) {
    if (v[i] <= v[i - 1] && v[i] < v[i + 1]) m.push_back(i);
  }
  if (n > 1) m.push_back(n - 1);
  return m;
}

int argmax_between(const std::vector<float>& v, int a, int b) {
  // Maximum-velocity frame strictly inside (a, b); falls back to the midpoint for adjacent frames.
  if (b - a < 2) return (a + b) / 2;
  int best = a + 1;
  for (int i = a + 1; i < b; ++i)
    if (v[i] > v[best]) best = i;
  return best;
}

}  // namespace

std::vector<FrameEvent> detect_expression_events(const std::vector<float>& velocity, const std::vector<float>& au,
                                                 Region region, MotionKind kind, const AnnotationOptions& o) {
  std::vector<FrameEvent> events;
  const auto minima = velocity_minima(velocity);
  const std::size_t n = minima.size();
  const double tau = o.au_threshold;
  std::size_t i = 0;
  while (i + 1 < n) {
    // Step 2: from anchor i1, the next minimum whose AU exceeds the anchor's by more than tau
    // (re-anchoring on lower minima on the way), extended while the AU keeps rising.
    std::size_t anchor = i, j = i + 1;
    while (j < n && au[minima[j]] - au[minima[anchor]] <= tau) {
      if (au[minima[j]] < au[minima[anchor]]) anchor = j;
      ++j;
    }
    if (j >= n) break;
    while (j + 1 < n && au[minima[j + 1]] > au[minima[j]]) ++j;
    const int i1 = minima[anchor], i2 = minima[j];
    // Step 3: onset = maximum-velocity frame inside (foot, i2), the foot being the last minimum before
    // i2 still within tau/2 of the anchor: the region's velocity also carries the other AU's moves, and
    // over a long flat stretch before the rise the fastest frame can be another expression letting go.
    std::size_t foot = anchor;
    for (std::size_t f = anchor + 1; f < j; ++f)
      if (au[minima[f]] <= au[i1] + tau * 0.5) foot = f;
    const int onset = argmax_between(velocity, minima[foot], i2);
    // Step 4: a later minimum i3 whose AU is below the plateau by more than tau; offset = the
    // maximum-velocity frame between the last plateau minimum and i3.
    float peak = au[i2];
    std::size_t last_high = j, k = j + 1;
    while (k < n && peak - au[minima[k]] <= tau) {
      if (au[minima[k]] >= peak - tau * 0.5) last_high = k;
      peak = std::max(peak, au[minima[k]]);
      ++k;
    }
    int offset;
    std::size_t next;
    if (k >= n) {
      offset = static_cast<int>(velocity.size()) - 1;  // held until the end of the clip
      next = n;
    } else {
      while (k + 1 < n && au[minima[k + 1]] < au[minima[k]]) ++k;
      offset = argmax_between(velocity, minima[last_high], minima[k]);
      next = k;
    }
    const double change = peak - au[i1];
    FrameEvent e;
    e.begin = onset;
    e.end = std::max(offset, onset + 1);
    e.meaning.region = region;
    e.meaning.kinds = {kind};
    e.meaning.intensity = change > o.strong_threshold ? MotionIntensity::kStrongly : MotionIntensity::kSlightly;
    e.strength = change;
    e.measurements["au_change"] = change;
    e.measurements["au_peak"] = peak;
    e.measurements["boundary_start_frame"] = i1;
    e.measurements["boundary_peak_frame"] = i2;
    events.push_back(std::move(e));
    i = next;
  }
  return events;
}

std::vector<FrameEvent> resolve_overlaps(std::vector<FrameEvent> events) {
  std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.strength > b.strength; });
  std::vector<FrameEvent> kept;
  for (auto& e : events) {
    std::vector<const FrameEvent*> rivals;  // kept events of the region that overlap e (sharing an end frame is no overlap)
    for (const auto& k : kept)
      if (k.meaning.region == e.meaning.region && e.begin < k.end && k.begin < e.end) rivals.push_back(&k);
    if (rivals.empty()) {
      kept.push_back(std::move(e));
      continue;
    }
    // The longest run of frames that no rival covers: a trimmed event ends where its rival's subtitle begins.
    auto taken = [&](int t) {
      return std::any_of(rivals.begin(), rivals.end(), [&](const FrameEvent* k) { return k->begin <= t && t <= k->end; });
    };
    int best_begin = 0, best_len = 0;
    for (int t = e.begin; t <= e.end; ++t) {
      if (taken(t)) continue;
      int u = t;
      while (u + 1 <= e.end && !taken(u + 1)) ++u;
      if (u - t + 1 > best_len) best_begin = t, best_len = u - t + 1;
      t = u;
    }
    const int length = e.end - e.begin + 1;
    if (2 * best_len < length) continue;
    e.measurements["trimmed_frames"] = length - best_len;
    e.begin = best_begin;
    e.end = best_begin + best_len - 1;
    kept.push_back(std::move(e));
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.begin < b.begin; });
  return kept;
}

}  // namespace t2s::annotate_detail
