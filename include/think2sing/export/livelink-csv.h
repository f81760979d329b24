#pragma once
// Motion -> Live Link Face CSV, the recording format of Epic's Live Link Face app, which Unreal's
// LiveLinkFaceImporter and MetaHuman animation tools read:
//   Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,...,RightEyeRoll
//   00:00:00:00.000,61,0.000000,...
// 52 ARKit blendshapes in the app's column order and capitalisation, then head and eye angles in
// radians. The blendshapes are head/arkit-weights.h's reading of the motion (a coefficient of the
// same ARKit name, JawOpen from the jaw's x rotation, clamped to 0..1; shapes the head lacks 0);
// head yaw, pitch, roll from R(global) * R(neck); eyes 0 (motions carry no gaze). docs/FORMATS.md.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

inline constexpr std::size_t kLiveLinkBlendShapes = 52;
inline constexpr std::size_t kLiveLinkColumns = 61;  // BlendShapeCount: 52 shapes + 9 angles

// Jaw rotation about x (radians) written as JawOpen = 1: head/arkit-weights.h's kJawOpenRadians.
inline constexpr float kLiveLinkJawOpenRadians = kJawOpenRadians;

// The 61 value columns in the app's order (52 blendshapes, then HeadYaw ... RightEyeRoll).
const std::array<std::string_view, kLiveLinkColumns>& livelink_columns();

// "HH:MM:SS:FF.mmm" of frame `frame` at `fps`: FF counts frames of the second at round(fps) and
// .mmm is the sub-frame fraction (0 for integer rates).
std::string livelink_timecode(std::size_t frame, float fps);

// Writes `out` atomically, one row per frame. Throws UserError for a head without ARKit names
// (FLAME: Live Link export needs the built-in head t2s-head-v1), for more expression coefficients
// than the head has, or for expression names that differ from the head's. Thread-safe.
void write_livelink_csv(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head);

}  // namespace t2s
