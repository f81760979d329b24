#include <gtest/gtest.h>

#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/dataset/importers.h"
#include "think2sing/io/npz.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/motion/motion-file.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

void write_tone(const fs::path& p) {
  std::vector<float> s(16000);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = 0.3f * static_cast<float>(std::sin(2 * M_PI * 220.0 * i / 16000.0));
  write_wav(p, s, 16000);
}

std::vector<float> ramp(std::size_t n, float scale) {
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = scale * static_cast<float>(i);
  return v;
}

TEST(Importers, EmocaPerFrameFolders) {
  auto dir = test::scratch_dir("import-emoca");
  auto clip = dir / "src" / "clip-a";
  for (int f = 0; f < 4; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d_000", f);
    fs::create_directories(clip / "frames" / name);
    std::vector<float> exp(50, 0.01f * f), pose = {0.1f * f, 0, 0, 0.2f, 0, 0};
    test::write_file(clip / "frames" / name / "exp.npy", serialize_npy(npy_float32({50}, exp)));
    test::write_file(clip / "frames" / name / "pose.npy", serialize_npy(npy_float32({6}, pose)));
    test::write_file(clip / "frames" / name / "shape.npy", serialize_npy(npy_float32({100}, std::vector<float>(100, 0.0f))));
  }
  write_tone(clip / "audio.wav");
  test::write_file(clip / "words.txt", "one line\n");
  auto s = import_corpus({"emoca", dir / "src", dir / "corpus", 25.0});
  ASSERT_EQ(s.imported, 1) << (s.failed.empty() ? "" : s.failed[0]);
  auto m = read_motion(dir / "corpus" / "clip-a" / "motion.npz");
  EXPECT_EQ(m.frames(), 4u);
  EXPECT_EQ(m.num_expressions, 50u);
  EXPECT_EQ(m.head_model, "flame");
  EXPECT_FLOAT_EQ(m.fps, 25.0f);
  EXPECT_FLOAT_EQ(m.expression[3 * 50 + 7], 0.03f);
  EXPECT_FLOAT_EQ(m.global_pose[3 * 2], 0.2f);
  EXPECT_FLOAT_EQ(m.jaw_pose[3 * 1], 0.2f);
  EXPECT_TRUE(fs::exists(dir / "corpus" / "clip-a" / "audio.wav"));
  EXPECT_TRUE(fs::exists(dir / "corpus" / "clip-a" / "lyrics.txt"));
  EXPECT_TRUE(fs::exists(dir / "corpus" / "clip-a" / "meta.json"));
}

TEST(Importers, DiffPoseTalkNpz) {
  auto dir = test::scratch_dir("import-dpt");
  auto clip = dir / "src" / "s1";
  fs::create_directories(clip);
  write_npz(clip / "motion.npz", {{"exp", npy_float32({5, 50}, ramp(250, 0.001f))},
                                  {"pose", npy_float32({5, 6}, ramp(30, 0.01f))},
                                  {"shape", npy_float32({100}, std::vector<float>(100, 0.0f))}});
  write_tone(clip / "vocal.wav");
  auto s = import_corpus({"diffposetalk", dir / "src", dir / "corpus", 30.0});
  ASSERT_EQ(s.imported, 1) << (s.failed.empty() ? "" : s.failed[0]);
  auto m = read_motion(dir / "corpus" / "s1" / "motion.npz");
  EXPECT_EQ(m.frames(), 5u);
  EXPECT_FLOAT_EQ(m.expression[2 * 50 + 1], 0.101f);
  EXPECT_FLOAT_EQ(m.global_pose[3 * 4 + 2], 0.26f);  // pose[4, 2] = (24 + 2) * 0.01
  EXPECT_FLOAT_EQ(m.jaw_pose[3 * 4], 0.27f);         // pose[4, 3]
}

TEST(Importers, SmplxNpzComposesNeckAndHead) {
  auto dir = test::scratch_dir("import-smplx");
  auto clip = dir / "src" / "take";
  fs::create_directories(clip);
  const std::size_t t = 3;
  std::vector<float> poses(t * 165, 0.0f);
  for (std::size_t i = 0; i < t; ++i) {
    poses[i * 165 + 1] = 0.5f;           // global about y
    poses[i * 165 + 36 + 1] = 0.1f;      // neck about y
    poses[i * 165 + 45 + 1] = 0.2f;      // head about y: composed = 0.3 about y
    poses[i * 165 + 66] = 0.25f;         // jaw about x
  }
  write_npz(clip / "take.npz", {{"expressions", npy_float32({t, 10}, ramp(t * 10, 0.1f))},
                                {"poses", npy_float32({t, 165}, poses)},
                                {"mocap_frame_rate", npy_float32_scalar(60.0f)}});
  write_tone(clip / "song.flac");
  auto s = import_corpus({"smplx", dir / "src", dir / "corpus", 30.0});
  ASSERT_EQ(s.imported, 1) << (s.failed.empty() ? "" : s.failed[0]);
  auto m = read_motion(dir / "corpus" / "take" / "motion.npz");
  EXPECT_FLOAT_EQ(m.fps, 60.0f);
  EXPECT_EQ(m.num_expressions, 10u);
  EXPECT_NEAR(m.neck_pose[1], 0.3f, 1e-5);
  EXPECT_NEAR(m.neck_pose[0], 0.0f, 1e-6);
  EXPECT_FLOAT_EQ(m.global_pose[1], 0.5f);
  EXPECT_FLOAT_EQ(m.jaw_pose[0], 0.25f);
  EXPECT_TRUE(fs::exists(dir / "corpus" / "take" / "audio.flac"));
}

TEST(Importers, BadClipsAreReportedAndSkipped) {
  auto dir = test::scratch_dir("import-bad");
  fs::create_directories(dir / "src" / "no-audio");
  write_npz(dir / "src" / "no-audio" / "m.npz", {{"exp", npy_float32({1, 50}, std::vector<float>(50, 0.0f))}});
  fs::create_directories(dir / "src" / "missing-pose");
  write_npz(dir / "src" / "missing-pose" / "m.npz", {{"exp", npy_float32({1, 50}, std::vector<float>(50, 0.0f))}});
  write_tone(dir / "src" / "missing-pose" / "a.wav");
  auto s = import_corpus({"diffposetalk", dir / "src", dir / "corpus", 30.0});
  EXPECT_EQ(s.imported, 0);
  ASSERT_EQ(s.failed.size(), 2u);
  EXPECT_NE(s.failed[0].find("missing key 'pose'"), std::string::npos) << s.failed[0];
  EXPECT_NE(s.failed[1].find("no audio file"), std::string::npos) << s.failed[1];
  EXPECT_TRUE(fs::is_empty(dir / "corpus"));
  EXPECT_THROW(import_corpus({"bvh", dir / "src", dir / "corpus", 30.0}), UserError);
}

}  // namespace
}  // namespace t2s
