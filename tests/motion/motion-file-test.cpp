#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/io/npz.h"
#include "think2sing/motion/motion-file.h"
#include "test-support.h"

namespace t2s {
namespace {

MotionSequence sample(std::size_t t, std::size_t e) {
  auto m = MotionSequence::zeros(t, e, 30.0f, "t2s-head-v1");
  for (std::size_t i = 0; i < t; ++i) {
    for (std::size_t j = 0; j < e; ++j) m.expression[i * e + j] = static_cast<float>(i) * 0.01f + static_cast<float>(j);
    m.jaw_pose[i * 3] = 0.1f * static_cast<float>(i);
  }
  m.expression_names.resize(e);
  for (std::size_t j = 0; j < e; ++j) m.expression_names[j] = j == 0 ? "browDownLeft" : "shape" + std::to_string(j);
  return m;
}

const std::string kPy = std::string(test::kPython) + " " + T2S_SOURCE_DIR + "/tests/python/npz_interop.py ";

TEST(MotionFile, RoundTripAndDeterministicBytes) {
  auto dir = test::scratch_dir("motion-rt");
  auto m = sample(12, 5);
  write_motion(dir / "a.npz", m);
  write_motion(dir / "b.npz", m);
  EXPECT_EQ(test::read_file(dir / "a.npz"), test::read_file(dir / "b.npz"));
  auto back = read_motion(dir / "a.npz");
  EXPECT_EQ(back.frames(), 12u);
  EXPECT_EQ(back.num_expressions, 5u);
  EXPECT_EQ(back.expression, m.expression);
  EXPECT_EQ(back.jaw_pose, m.jaw_pose);
  EXPECT_EQ(back.head_model, "t2s-head-v1");
  EXPECT_EQ(back.expression_names, m.expression_names);
  EXPECT_FLOAT_EQ(back.fps, 30.0f);
}

TEST(MotionFile, NumpyLoadsOurFile) {
  auto dir = test::scratch_dir("motion-numpy-read");
  write_motion(dir / "m.npz", sample(9, 4));
  auto r = test::run_command(kPy + "check " + (dir / "m.npz").string() + " 9 4");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(MotionFile, WeLoadNumpysFile) {
  auto dir = test::scratch_dir("motion-numpy-write");
  auto path = dir / "np.npz";
  auto r = test::run_command(kPy + "write " + path.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto m = read_motion(path);  // float64, compressed, no global_pose/head_model/names
  EXPECT_EQ(m.frames(), 7u);
  EXPECT_EQ(m.num_expressions, 5u);
  EXPECT_FLOAT_EQ(m.fps, 25.0f);
  EXPECT_FLOAT_EQ(m.expression[3 * 5 + 2], 8.5f);  // (3*5+2) * 0.5
  EXPECT_FLOAT_EQ(m.jaw_pose[6 * 3], 0.3f);
  EXPECT_FLOAT_EQ(m.neck_pose[1], -0.2f);
  EXPECT_FLOAT_EQ(m.global_pose[0], 0.0f);
  EXPECT_EQ(m.head_model, "unknown");
  EXPECT_TRUE(m.expression_names.empty());
}

TEST(MotionFile, BadFilesGiveClearErrors) {
  auto dir = test::scratch_dir("motion-bad");
  auto expect_error = [&](const std::map<std::string, NpyArray>& arrays, const std::string& needle) {
    auto path = dir / "bad.npz";
    write_npz(path, arrays);
    try {
      read_motion(path);
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const UserError& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find("bad.npz"), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  };
  auto jaw = npy_float32({2, 3}, std::vector<float>(6, 0.0f));
  auto expr = npy_float32({2, 4}, std::vector<float>(8, 0.0f));
  auto fps = npy_float32_scalar(30.0f);
  expect_error({{"expression", expr}, {"fps", fps}}, "missing key 'jaw_pose'");
  expect_error({{"expression", expr}, {"jaw_pose", npy_float32({3, 2}, std::vector<float>(6, 0.0f))}, {"fps", fps}},
               "jaw_pose must have shape [T, 3]");
  expect_error({{"expression", npy_float32({3, 4}, std::vector<float>(12, 0.0f))}, {"jaw_pose", jaw}, {"fps", fps}},
               "expression has 3 frames");
  std::vector<float> nan_expr(8, 0.0f);
  nan_expr[5] = NAN;
  expect_error({{"expression", npy_float32({2, 4}, nan_expr)}, {"jaw_pose", jaw}, {"fps", fps}}, "non-finite value (NaN/Inf) at frame 1");
  expect_error({{"expression", expr}, {"jaw_pose", jaw}, {"fps", npy_float32_scalar(0.0f)}}, "fps must be");
  expect_error({{"expression", expr}, {"jaw_pose", jaw}, {"fps", npy_unicode({"thirty"}, true)}}, "expected a numeric array");
  expect_error({{"expression", expr}, {"jaw_pose", jaw}, {"fps", fps}, {"expression_names", npy_unicode({"a"}, false)}},
               "expression_names has 1 names for 4");
}

}  // namespace
}  // namespace t2s
