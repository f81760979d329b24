// Live Link Face CSV: header, timecodes, the blendshape and head-angle mapping, FLAME refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "export-fixtures.h"
#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(test::read_file(path));
  for (std::string line; std::getline(ss, line);) rows.push_back(split(line, ','));
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(LiveLinkCsv, HeaderAndRows) {
  const auto head = make_builtin_head();
  const MotionSequence motion = test::singing_motion(2.0, 30.0f);
  const auto path = test::scratch_dir("livelink-rows") / "take.csv";
  write_livelink_csv(path, motion, *head);
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), motion.frames() + 1);
  const auto& h = rows[0];
  ASSERT_EQ(h.size(), 63u);
  EXPECT_EQ(h[0], "Timecode");
  EXPECT_EQ(h[1], "BlendShapeCount");
  EXPECT_EQ(h[2], "EyeBlinkLeft");
  EXPECT_EQ(h[3], "EyeLookDownLeft");
  EXPECT_EQ(h[19], "JawOpen");
  EXPECT_EQ(h[53], "TongueOut");
  EXPECT_EQ(h[54], "HeadYaw");
  EXPECT_EQ(h[62], "RightEyeRoll");
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 63u) << "row " << r;
    EXPECT_EQ(rows[r][1], "61");
    EXPECT_EQ(rows[r][0], livelink_timecode(r - 1, motion.fps));
  }
  // Values: ARKit names by case-insensitive first letter, jaw from the pose, missing shapes 0.
  const int smile = test::expression_index(*head, "mouthSmileLeft");
  const std::size_t e = motion.num_expressions;
  for (std::size_t t = 0; t < motion.frames(); t += 7) {
    const auto& row = rows[t + 1];
    EXPECT_NEAR(std::stod(row[column(h, "MouthSmileLeft")]), motion.expression[t * e + smile], 1e-6);
    EXPECT_NEAR(std::stod(row[column(h, "JawOpen")]), std::min(1.0f, motion.jaw_pose[t * 3] / kLiveLinkJawOpenRadians), 1e-6);
    for (const char* zero : {"EyeLookDownLeft", "TongueOut", "LeftEyeYaw", "RightEyePitch"}) {
      EXPECT_EQ(std::stod(row[column(h, zero)]), 0.0) << zero;
    }
  }
}

TEST(LiveLinkCsv, ClampsShapesAndDecomposesTheHeadRotation) {
  const auto head = make_builtin_head();
  MotionSequence m = MotionSequence::zeros(4, head->num_expressions(), 60.0f, head->id());
  const int brow = test::expression_index(*head, "browInnerUp");
  m.expression[0 * m.num_expressions + brow] = 1.7f;
  m.expression[1 * m.num_expressions + brow] = -0.4f;
  m.jaw_pose[2 * 3] = 0.7f;  // twice the JawOpen = 1 angle
  m.jaw_pose[3 * 3] = -0.1f;
  // Frames 0-2: pure yaw, pitch, roll of the neck; frame 3: global and neck together.
  m.neck_pose[0 * 3 + 1] = 0.3f;
  m.neck_pose[1 * 3 + 0] = -0.2f;
  m.neck_pose[2 * 3 + 2] = 0.25f;
  m.global_pose[3 * 3 + 1] = 0.2f;
  m.neck_pose[3 * 3 + 0] = 0.3f;
  m.neck_pose[3 * 3 + 2] = -0.1f;
  const auto path = test::scratch_dir("livelink-values") / "take.csv";
  write_livelink_csv(path, m, *head);
  const auto rows = read_csv(path);
  const auto& h = rows[0];
  auto value = [&](std::size_t t, const char* name) { return std::stod(rows[t + 1][column(h, name)]); };
  EXPECT_EQ(value(0, "BrowInnerUp"), 1.0);
  EXPECT_EQ(value(1, "BrowInnerUp"), 0.0);
  EXPECT_EQ(value(2, "JawOpen"), 1.0);
  EXPECT_EQ(value(3, "JawOpen"), 0.0);
  EXPECT_NEAR(value(0, "HeadYaw"), 0.3, 1e-6);
  EXPECT_NEAR(value(0, "HeadPitch"), 0.0, 1e-6);
  EXPECT_NEAR(value(1, "HeadPitch"), -0.2, 1e-6);
  EXPECT_NEAR(value(1, "HeadYaw"), 0.0, 1e-6);
  EXPECT_NEAR(value(2, "HeadRoll"), 0.25, 1e-6);
  // Frame 3: Ry(yaw) Rx(pitch) Rz(roll) rebuilds R(global) R(neck).
  const double yaw = value(3, "HeadYaw"), pitch = value(3, "HeadPitch"), roll = value(3, "HeadRoll");
  auto mul = [](const std::array<float, 9>& a, const std::array<float, 9>& b) {
    std::array<float, 9> c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    return c;
  };
  const auto want = mul(rodrigues({0.0f, 0.2f, 0.0f}), rodrigues({0.3f, 0.0f, -0.1f}));
  const auto got = mul(mul(rodrigues({0.0f, float(yaw), 0.0f}), rodrigues({float(pitch), 0.0f, 0.0f})),
                       rodrigues({0.0f, 0.0f, float(roll)}));
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(got[k], want[k], 1e-5) << k;
}

TEST(LiveLinkCsv, Timecodes) {
  EXPECT_EQ(livelink_timecode(0, 30.0f), "00:00:00:00.000");
  EXPECT_EQ(livelink_timecode(29, 30.0f), "00:00:00:29.000");
  EXPECT_EQ(livelink_timecode(31, 30.0f), "00:00:01:01.000");
  EXPECT_EQ(livelink_timecode(60 * 60 * 60 + 61 * 60 + 5, 60.0f), "01:01:01:05.000");
  // A non-integer rate counts frames of round(fps) with a sub-frame fraction.
  EXPECT_EQ(livelink_timecode(1, 29.97f), "00:00:00:01.001");
  EXPECT_EQ(livelink_timecode(1, 24.5f), "00:00:00:01.020");
}

TEST(LiveLinkCsv, RefusesHeadsWithoutArkitNames) {
  const LinearHeadModel flame(test::flame_like_data(false));
  MotionSequence m = MotionSequence::zeros(3, flame.num_expressions(), 30.0f, flame.id());
  const auto dir = test::scratch_dir("livelink-flame");
  try {
    write_livelink_csv(dir / "take.csv", m, flame);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("t2s-head-v1"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace t2s
