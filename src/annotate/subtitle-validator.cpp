#include "think2sing/annotate/subtitle-validator.h"

#include <algorithm>
#include <cstdio>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/io/srt.h"

namespace t2s {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

}  // namespace

double ValidationRules::min_duration(Region region) const {
  switch (region) {
    case Region::kEyebrows: return min_duration_eyebrows;
    case Region::kEyes: return min_duration_eyes;
    case Region::kMouth: return min_duration_mouth;
    case Region::kNeck: return min_duration_neck;
  }
  return 0.0;
}

std::vector<ValidationIssue> validate_subtitles(const std::vector<MotionSubtitle>& subs, const ValidationRules& rules) {
  std::vector<ValidationIssue> issues;
  auto add = [&](const MotionSubtitle& s, const char* code, std::string message) {
    issues.push_back({s.line_number, s.region, code, std::move(message)});
  };
  for (const auto& s : subs) {
    if (!parse_meaning(s.region, s.description)) {
      add(s, "vocabulary", "'" + s.description + "' is not in the " + std::string(region_name(s.region)) +
                               " vocabulary (see `think2sing subtitles --help` / docs/FORMATS.md)");
    }
    if (!(s.end > s.start)) {
      add(s, "reversed", "end " + format_srt_time(s.end) + " is not after start " + format_srt_time(s.start));
      continue;
    }
    if (s.start < -rules.tolerance || (rules.duration >= 0 && s.end > rules.duration + rules.tolerance)) {
      add(s, "outside_clip", "interval " + format_srt_time(s.start) + " --> " + format_srt_time(s.end) +
                                 " lies outside the clip (0 to " + seconds(std::max(0.0, rules.duration)) + ")");
    }
    double need = rules.min_duration(s.region);
    if (s.end - s.start + 1e-9 < need) {
      add(s, "too_short", "lasts " + seconds(s.end - s.start) + ", shorter than the minimum " + seconds(need) + " for " +
                              std::string(region_name(s.region)));
    }
  }
  for (Region r : kAllRegions) {
    std::vector<const MotionSubtitle*> in_region;
    for (const auto& s : subs)
      if (s.region == r && s.end > s.start) in_region.push_back(&s);
    std::sort(in_region.begin(), in_region.end(), [](auto* a, auto* b) { return a->start < b->start; });
    for (std::size_t i = 1; i < in_region.size(); ++i) {
      const auto* prev = in_region[i - 1];
      const auto* cur = in_region[i];
      if (cur->start < prev->end - rules.tolerance) {
        add(*cur, "overlap", "overlaps the " + std::string(region_name(r)) + " event " + format_srt_time(prev->start) +
                                 " --> " + format_srt_time(prev->end) + (prev->line_number ? " (line " + std::to_string(prev->line_number) + ")" : "") +
                                 "; one region shows one motion at a time");
      }
    }
  }
  std::stable_sort(issues.begin(), issues.end(), [](const auto& a, const auto& b) { return a.line_number < b.line_number; });
  return issues;
}

std::string format_issue(const ValidationIssue& issue, const std::string& source) {
  std::string out = source;
  if (issue.line_number > 0) out += ":" + std::to_string(issue.line_number);
  return out + ": " + std::string(region_name(issue.region)) + ": " + issue.message;
}

}  // namespace t2s
