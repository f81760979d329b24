#include "think2sing/server/subtitle-json.h"

#include <optional>

#include <fmt/format.h>

#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/annotate/vocabulary.h"
#include "think2sing/core/error.h"

namespace t2s {
using nlohmann::json;

json subtitles_to_json(const std::vector<MotionSubtitle>& subtitles) {
  json out = json::array();
  for (const auto& s : subtitles) {
    const auto meaning = parse_meaning(s.region, s.description);
    out.push_back({{"start", s.start},
                   {"end", s.end},
                   {"region", region_name(s.region)},
                   {"description", s.description},
                   {"canonical", meaning ? json(describe(*meaning, 0, true)) : json()}});
  }
  return out;
}

std::vector<MotionSubtitle> subtitles_from_json(const json& array) {
  if (!array.is_array()) throw UserError("subtitles: expected an array of {start, end, region, description}");
  std::vector<MotionSubtitle> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const json& e = array[i];
    const auto where = fmt::format("subtitles[{}]", i);
    if (!e.is_object()) throw UserError(where + ": expected an object");
    for (const char* key : {"start", "end"}) {
      if (!e.contains(key) || !e[key].is_number()) throw UserError(fmt::format("{}: '{}' must be a number of seconds", where, key));
    }
    for (const char* key : {"region", "description"}) {
      if (!e.contains(key) || !e[key].is_string()) throw UserError(fmt::format("{}: '{}' must be a string", where, key));
    }
    const auto region = parse_region(e["region"].get<std::string>());
    if (!region) throw UserError(fmt::format("{}: unknown region '{}'", where, e["region"].get<std::string>()));
    MotionSubtitle s;
    s.start = e["start"].get<double>();
    s.end = e["end"].get<double>();
    s.region = *region;
    s.description = e["description"].get<std::string>();
    s.line_number = static_cast<int>(i) + 1;
    out.push_back(std::move(s));
  }
  return out;
}

json vocabulary_json() {
  json out = json::object();
  auto add = [&](const MotionMeaning& m) {
    const std::string d = describe(m, 0, true);
    if (!d.empty() && parse_meaning(m.region, d) == m) out[std::string(region_name(m.region))].push_back(d);
  };
  for (MotionKind k : {MotionKind::kBrowRaise, MotionKind::kBrowLower, MotionKind::kSmileSinging, MotionKind::kSmileClosed,
                       MotionKind::kFrown}) {
    for (MotionIntensity i : {MotionIntensity::kStrongly, MotionIntensity::kSlightly}) add({motion_kind_region(k), {k}, i});
  }
  for (MotionKind k : {MotionKind::kEyeWiden, MotionKind::kEyeSquint, MotionKind::kEyeClose}) add({Region::kEyes, {k}});
  const std::vector<std::optional<MotionKind>> pitch = {std::nullopt, MotionKind::kHeadUp, MotionKind::kHeadDown};
  const std::vector<std::optional<MotionKind>> yaw = {std::nullopt, MotionKind::kTurnLeft, MotionKind::kTurnRight};
  const std::vector<std::optional<MotionKind>> roll = {std::nullopt, MotionKind::kTiltLeft, MotionKind::kTiltRight};
  for (const auto& p : pitch) {
    for (const auto& y : yaw) {
      for (const auto& r : roll) {
        MotionMeaning m{Region::kNeck, {}, MotionIntensity::kNone};
        for (const auto& k : {p, y, r}) {
          if (k) m.kinds.push_back(*k);
        }
        if (!m.kinds.empty()) add(m);
      }
    }
  }
  add({Region::kNeck, {MotionKind::kSway}});
  return out;
}

json validation_json(const std::vector<MotionSubtitle>& subtitles, double duration) {
  ValidationRules rules;
  rules.duration = duration;
  json issues = json::array();
  for (const auto& issue : validate_subtitles(subtitles, rules)) {
    issues.push_back({{"index", issue.line_number - 1},
                      {"region", region_name(issue.region)},
                      {"code", issue.code},
                      {"message", issue.message}});
  }
  return {{"valid", issues.empty()}, {"issues", issues}};
}

}  // namespace t2s
