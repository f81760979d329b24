#include "think2sing/audio/vocal-activity.h"

#include <algorithm>
#include <cmath>

#include "think2sing/audio/loudness.h"

namespace t2s {

double vocal_gate_dbfs(const std::vector<HopFeature>& hops, const VocalActivityConfig& config) {
  std::vector<float> levels;
  levels.reserve(hops.size());
  for (const auto& h : hops) {
    if (h.loudness_dbfs > kSilenceDbfs) levels.push_back(h.loudness_dbfs);
  }
  if (levels.empty()) return 0.0;  // all digital silence: nothing passes
  auto at = levels.begin() + static_cast<std::ptrdiff_t>(0.95 * (levels.size() - 1));
  std::nth_element(levels.begin(), at, levels.end());
  return std::max(config.absolute_floor_dbfs, static_cast<double>(*at) - config.gate_below_peak_db);
}

std::vector<Phrase> detect_phrases(const std::vector<HopFeature>& hops, const VocalActivityConfig& config) {
  const double gate = vocal_gate_dbfs(hops, config);
  const auto n = static_cast<std::ptrdiff_t>(hops.size());
  auto loud = [&](std::ptrdiff_t j) { return hops[j].loudness_dbfs >= gate; };
  auto active = [&](std::ptrdiff_t j) { return hops[j].f0_hz > 0.0f && loud(j); };
  const auto silent_gap = static_cast<std::ptrdiff_t>(std::lround(config.max_silent_gap_s / kHopSeconds));
  const auto consonant_gap = static_cast<std::ptrdiff_t>(std::lround(config.max_consonant_gap_s / kHopSeconds));
  const auto edge = static_cast<std::ptrdiff_t>(std::lround(config.max_edge_extension_s / kHopSeconds));

  // Runs of active hops [first, last], joined across bridgeable gaps.
  std::vector<std::pair<std::ptrdiff_t, std::ptrdiff_t>> runs;
  for (std::ptrdiff_t j = 0; j < n;) {
    if (!active(j)) {
      ++j;
      continue;
    }
    std::ptrdiff_t last = j;
    while (last + 1 < n && active(last + 1)) ++last;
    if (!runs.empty()) {
      const std::ptrdiff_t gap_first = runs.back().second + 1, gap = j - gap_first;
      bool all_loud = true;
      for (std::ptrdiff_t g = gap_first; g < j && all_loud; ++g) all_loud = loud(g);
      if (gap <= silent_gap || (all_loud && gap <= consonant_gap)) {
        runs.back().second = last;
        j = last + 1;
        continue;
      }
    }
    runs.emplace_back(j, last);
    j = last + 1;
  }

  std::vector<Phrase> phrases;
  std::ptrdiff_t previous_end = -1;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    auto [first, last] = runs[r];
    const std::ptrdiff_t next_first = r + 1 < runs.size() ? runs[r + 1].first : n;
    for (std::ptrdiff_t k = 0; k < edge && first - 1 > previous_end && loud(first - 1); ++k) --first;
    for (std::ptrdiff_t k = 0; k < edge && last + 1 < next_first && loud(last + 1); ++k) ++last;
    previous_end = last;
    Phrase p{(static_cast<double>(first) - 0.5) * kHopSeconds, (static_cast<double>(last) + 0.5) * kHopSeconds};
    p.start = std::max(0.0, p.start);
    if (p.duration() >= config.min_phrase_s) phrases.push_back(p);
  }
  return phrases;
}

std::vector<Phrase> merge_phrases(const std::vector<Phrase>& phrases, double min_gap_s) {
  std::vector<Phrase> out;
  for (const auto& p : phrases) {
    if (!out.empty() && p.start - out.back().end < min_gap_s) {
      out.back().end = std::max(out.back().end, p.end);
    } else {
      out.push_back(p);
    }
  }
  return out;
}

double active_seconds(const std::vector<Phrase>& phrases, double start, double end) {
  double total = 0.0;
  for (const auto& p : phrases) total += std::max(0.0, std::min(end, p.end) - std::max(start, p.start));
  return total;
}

std::vector<Phrase> intersect_phrases(const std::vector<Phrase>& phrases, const std::vector<Phrase>& spans,
                                      double min_s) {
  std::vector<Phrase> out;
  std::size_t k = 0;
  for (const auto& p : phrases) {
    while (k < spans.size() && spans[k].end <= p.start) ++k;
    for (std::size_t j = k; j < spans.size() && spans[j].start < p.end; ++j) {
      const Phrase part{std::max(p.start, spans[j].start), std::min(p.end, spans[j].end)};
      if (part.duration() >= min_s) out.push_back(part);
    }
  }
  return out;
}

}  // namespace t2s
