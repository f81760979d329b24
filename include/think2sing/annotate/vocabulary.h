#pragma once
// The motion-subtitle vocabularies of the paper's supplementary (tables "Description vocabulary
// for eyebrows and mouth", "... eyes", "... neck"), and the meaning behind each description.
//
//   eyebrows/mouth: "<motion> <intensity>"      e.g. "raise slightly", "smile with parted lips strongly"
//   eyes:           "The eyes <state>."          e.g. "The eyes squint."
//   neck:           "The head <des_x>, <des_y>, <des_z>" (only the axes that move), e.g.
//                   "The head lifts, turns left", "The head sways to the rhythm"
// Neck verbs are written in the third person ("turns"); the paper's base forms ("turn") are
// accepted on input. Left/right are the singer's own left/right.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

enum class MotionKind {
  kBrowLower, kBrowRaise,                        // eyebrows
  kSmileSinging, kSmileClosed, kFrown,           // mouth
  kEyeWiden, kEyeSquint, kEyeClose,              // eyes
  kHeadUp, kHeadDown, kTurnLeft, kTurnRight, kTiltLeft, kTiltRight, kSway,  // neck
};
enum class MotionIntensity { kNone, kSlightly, kStrongly };

std::string_view motion_kind_name(MotionKind k);  // "brow_raise", "smile_singing", "turn_left", ...
Region motion_kind_region(MotionKind k);

// What a description means. Eyebrows/mouth: one kind + an intensity. Eyes: one kind.
// Neck: one kind per moving axis (pitch, yaw, roll order), intensity kNone.
struct MotionMeaning {
  Region region = Region::kMouth;
  std::vector<MotionKind> kinds;
  MotionIntensity intensity = MotionIntensity::kNone;
  bool operator==(const MotionMeaning&) const = default;
};

// Parses a description of `region` (case-insensitive, final period optional). nullopt when a word
// is outside the vocabulary or the kinds do not belong to the region.
std::optional<MotionMeaning> parse_meaning(Region region, std::string_view description);

// Writes a description. `variant` picks among synonyms (any integer; the same variant gives the
// same text); canonical = the first synonym of every slot.
std::string describe(const MotionMeaning& meaning, std::uint64_t variant, bool canonical = false);

// Every synonym of every slot, for prompts and the studio's pickers: "<region>: <description>" lines
// in canonical form with the number of synonyms per slot.
std::vector<std::string> vocabulary_listing();

}  // namespace t2s
