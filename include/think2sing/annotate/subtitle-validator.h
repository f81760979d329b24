#pragma once
// The motion-subtitle validator: every annotation output, every Sing-CoT answer and every user
// edit passes through it. Checks: known region, description inside the vocabulary of its region,
// start < end, inside the clip, no overlapping events within a region, minimum durations
// (0.5 s for eyes and neck as the paper's annotation drops shorter actions; 0.2 s for brows/mouth).
#include <string>
#include <vector>

#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct ValidationRules {
  double duration = -1.0;       // clip length in seconds; < 0 = unknown (no end check)
  double tolerance = 0.05;      // seconds of slack at the clip edges and for overlaps
  double min_duration_eyebrows = 0.2;
  double min_duration_eyes = 0.5;
  double min_duration_mouth = 0.2;
  double min_duration_neck = 0.5;

  double min_duration(Region region) const;
};

struct ValidationIssue {
  int line_number = 0;  // of the subtitle in its source (0 when generated in memory)
  Region region = Region::kMouth;
  std::string code;     // vocabulary, reversed, outside_clip, overlap, too_short
  std::string message;  // a sentence a person (or an LLM in a feedback round) can act on
};

// Returns every problem found (empty = valid).
std::vector<ValidationIssue> validate_subtitles(const std::vector<MotionSubtitle>& subtitles, const ValidationRules& rules);

// "SOURCE:LINE: region: message" (LINE omitted when 0).
std::string format_issue(const ValidationIssue& issue, const std::string& source);

}  // namespace t2s
