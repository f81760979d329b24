#include "think2sing/reasoning/subtitle-match.h"

#include <algorithm>
#include <optional>
#include <tuple>

#include "think2sing/annotate/vocabulary.h"

namespace t2s {

double temporal_iou(const MotionSubtitle& a, const MotionSubtitle& b) {
  const double inter = std::max(0.0, std::min(a.end, b.end) - std::max(a.start, b.start));
  const double uni = std::max(a.end, b.end) - std::min(a.start, b.start);
  return uni > 0.0 ? inter / uni : 0.0;
}

std::array<EventCounts, 4> match_events(const std::vector<MotionSubtitle>& predicted, const std::vector<MotionSubtitle>& truth,
                                        double min_iou) {
  std::array<EventCounts, 4> out{};
  for (std::size_t r = 0; r < kAllRegions.size(); ++r) {
    const Region region = kAllRegions[r];
    std::vector<std::pair<const MotionSubtitle*, std::optional<MotionMeaning>>> p, t;
    for (const auto& s : predicted)
      if (s.region == region) p.push_back({&s, parse_meaning(region, s.description)});
    for (const auto& s : truth)
      if (s.region == region) t.push_back({&s, parse_meaning(region, s.description)});
    out[r].predicted = static_cast<int>(p.size());
    out[r].truth = static_cast<int>(t.size());
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = 0; j < t.size(); ++j) {
        if (!p[i].second || !t[j].second || !(*p[i].second == *t[j].second)) continue;
        const double iou = temporal_iou(*p[i].first, *t[j].first);
        if (iou >= min_iou) pairs.emplace_back(iou, i, j);
      }
    std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
    std::vector<bool> used_p(p.size()), used_t(t.size());
    for (const auto& [iou, i, j] : pairs) {
      if (used_p[i] || used_t[j]) continue;
      used_p[i] = used_t[j] = true;
      ++out[r].matched;
    }
  }
  return out;
}

}  // namespace t2s
