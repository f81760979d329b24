#include "think2sing/export/livelink-csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "motion-head-check.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace {

// Head angles (radians) of R = Ry(yaw) * Rx(pitch) * Rz(roll), row-major R: yaw about the
// vertical axis (positive turns the face towards its left, +x), pitch about the turned x axis
// (positive tips the face down), roll about the face's forward axis (positive raises its left
// side, tilting it towards its right shoulder).
std::array<double, 3> yaw_pitch_roll(const std::array<float, 9>& r) {
  const double pitch = std::asin(std::clamp(-double(r[5]), -1.0, 1.0));
  const double yaw = std::atan2(double(r[2]), double(r[8]));
  const double roll = std::atan2(double(r[3]), double(r[4]));
  return {yaw, pitch, roll};
}

std::array<float, 9> multiply(const std::array<float, 9>& a, const std::array<float, 9>& b) {
  std::array<float, 9> c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    }
  }
  return c;
}

}  // namespace

const std::array<std::string_view, kLiveLinkColumns>& livelink_columns() {
  // The header of the Live Link Face app's CSV recordings: ARKit's 52 names in its order, capitalised
  // (EyeBlinkLeft, ..., TongueOut), then the head and eye angles.
  static const std::array<std::string, kLiveLinkColumns> kNames = [] {
    std::array<std::string, kLiveLinkColumns> names;
    for (std::size_t c = 0; c < kLiveLinkBlendShapes; ++c) {
      names[c] = std::string(arkit_channel_names()[c]);
      names[c][0] = static_cast<char>(std::toupper(static_cast<unsigned char>(names[c][0])));
    }
    constexpr const char* kAngles[] = {"HeadYaw",     "HeadPitch",    "HeadRoll",     "LeftEyeYaw", "LeftEyePitch",
                                       "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
    for (std::size_t k = 0; k < kLiveLinkColumns - kLiveLinkBlendShapes; ++k) names[kLiveLinkBlendShapes + k] = kAngles[k];
    return names;
  }();
  static const std::array<std::string_view, kLiveLinkColumns> kColumns = [] {
    std::array<std::string_view, kLiveLinkColumns> views;
    for (std::size_t c = 0; c < kLiveLinkColumns; ++c) views[c] = kNames[c];
    return views;
  }();
  return kColumns;
}

std::string livelink_timecode(std::size_t frame, float fps) {
  const double rate = std::max(1.0, std::round(double(fps)));
  // Position in frames of the timecode rate; exact for integer fps.
  const double x = static_cast<double>(frame) * rate / fps;
  const double whole = std::floor(x + 1e-6);
  const auto total = static_cast<long long>(whole);
  const int sub = std::min(999, static_cast<int>(std::lround(std::max(0.0, x - whole) * 1000.0)));
  const auto r = static_cast<long long>(rate);
  const long long seconds = total / r;
  return fmt::format("{:02d}:{:02d}:{:02d}:{:02d}.{:03d}", seconds / 3600, (seconds / 60) % 60, seconds % 60, total % r,
                     sub);
}

void write_livelink_csv(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head) {
  if (head.expression_names().empty()) {
    throw UserError(fmt::format("Live Link export needs a head with ARKit blendshapes, the built-in head ({}); head '{}' "
                                "has an unnamed expression basis (FLAME). Export glb or obj-seq instead",
                                kBuiltinHeadId, head.id()));
  }
  check_motion_for_head(motion, head);
  const auto& columns = livelink_columns();
  const ArkitWeights weights = arkit_weights(motion, head);  // in ARKit's range, as head.glb animates them
  constexpr std::size_t kHeadYaw = 52;

  std::string text = "Timecode,BlendShapeCount";
  for (auto c : columns) fmt::format_to(std::back_inserter(text), ",{}", c);
  text += '\n';
  std::array<double, kLiveLinkColumns> row;
  for (std::size_t t = 0; t < motion.frames(); ++t) {
    row.fill(0.0);
    for (std::size_t c = 0; c < kLiveLinkBlendShapes; ++c) row[c] = weights.weight(t, c);
    const HeadPose pose = HeadModel::frame_pose(motion, t, {});
    const auto head_angles = yaw_pitch_roll(multiply(rodrigues(pose.global), rodrigues(pose.neck)));
    std::copy(head_angles.begin(), head_angles.end(), row.begin() + kHeadYaw);
    // Eye yaw/pitch/roll stay 0: motions carry no gaze.
    text += livelink_timecode(t, motion.fps);
    fmt::format_to(std::back_inserter(text), ",{}", kLiveLinkColumns);
    for (double x : row) fmt::format_to(std::back_inserter(text), ",{:.6f}", std::abs(x) < 5e-7 ? 0.0 : x);
    text += '\n';
  }
  write_file_atomic(out, text);
}

}  // namespace t2s
