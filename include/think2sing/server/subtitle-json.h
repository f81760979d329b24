#pragma once
// Motion subtitles as the studio's JSON API carries them, the vocabulary the page's pickers
// offer, and the validator's verdict on an edit.
//
//   subtitle: {"start": s, "end": s, "region": "mouth", "description": "smile with parted lips extremely",
//              "canonical": "smile strongly"}
// "canonical" (written, never read) is the description's meaning in the vocabulary's first
// synonyms, as the page's pickers list it; null when the description is outside the vocabulary.
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

nlohmann::json subtitles_to_json(const std::vector<MotionSubtitle>& subtitles);

// Throws UserError naming the entry ("subtitles[3]: ...") for a missing or mistyped field or an
// unknown region. line_number is set to the 1-based index, so validator issues point back to it.
std::vector<MotionSubtitle> subtitles_from_json(const nlohmann::json& array);

// {"eyebrows": [...], "eyes": [...], "mouth": [...], "neck": [...]}: every canonical description
// of each region (every motion x intensity; for the neck every combination of one pitch, one yaw
// and one roll motion, and the sway), each accepted by the validator.
nlohmann::json vocabulary_json();

// {"valid": bool, "issues": [{"index": i (0-based), "region", "code", "message"}]} from
// validate_subtitles with the clip `duration` (seconds, < 0 = unknown).
nlohmann::json validation_json(const std::vector<MotionSubtitle>& subtitles, double duration);

}  // namespace t2s
