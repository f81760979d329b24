// `think2sing animate` end to end with the embedded default model (models/think2sing-small.t2s):
// every output of the bundled song, editing by subtitles, determinism, and bad inputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "../export/glb-reader.h"
#include "test-support.h"
#include "think2sing/head/arkit-weights.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

const fs::path kSong = fs::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.flac";
const fs::path kLyrics = fs::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.txt";

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(test::read_file(p)); }

// The demo song animated once (with video) per build of the binary and shared by the tests of this
// file, which ctest runs as parallel processes (hence the locked shared folder).
const fs::path& demo_run() {
  static const fs::path dir = [] {
    std::string error;
    fs::path d = test::shared_test_data("animate-demo", {"animate " + q(kSong) + " --lyrics " + q(kLyrics) + " -o {root}"}, &error);
    EXPECT_TRUE(error.empty()) << error;
    return d;
  }();
  return dir;
}

double stream_duration(const nlohmann::json& stream) {
  return std::stod(stream.value("duration", std::string("-1")));
}

TEST(Animate, DemoSongWritesEveryOutput) {
  const fs::path& d = demo_run();
  for (const char* f : {"analysis.json", "subtitles.srt", "motion.npz", "head.glb", "livelink.csv", "preview.mp4", "run.json"})
    EXPECT_TRUE(fs::is_regular_file(d / f)) << f;
  const auto run = read_json(d / "run.json");
  const double duration = run.at("duration_s").get<double>();
  EXPECT_NEAR(duration, 19.18, 0.05);
  for (const char* stage : {"analyze", "subtitles", "generate", "export", "video"})
    EXPECT_TRUE(run.at("timings_s").contains(stage)) << stage;
  EXPECT_EQ(run.at("subtitles").at("source"), "sing-cot");
  EXPECT_NE(run.at("subtitles").at("index").get<std::string>(), "") << "the default model's AGRA index is used";

  // ffprobe: an H.264 stream and an AAC stream of the song's duration (+-0.1 s)
  auto probe = test::run_command("ffprobe -v error -show_streams -of json " + q(d / "preview.mp4"));
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  const auto streams = nlohmann::json::parse(probe.output).at("streams");
  bool video = false, audio = false;
  for (const auto& s : streams) {
    if (s.at("codec_name") == "h264") {
      video = true;
      EXPECT_NEAR(stream_duration(s), duration, 0.1);
    }
    if (s.at("codec_name") == "aac") {
      audio = true;
      EXPECT_NEAR(stream_duration(s), duration, 0.1);
    }
  }
  EXPECT_TRUE(video && audio) << probe.output;

  // numpy reads the motion; frames at 30 fps cover the song
  auto py = test::run_command(std::string(test::kPython) + " -c \"import numpy as np; m = np.load('" +
                              (d / "motion.npz").string() +
                              "'); print(m['expression'].shape[0], m['expression'].shape[1], m['jaw_pose'].shape[1], float(m['fps']))\"");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  std::istringstream ps(py.output);
  int frames = 0, e = 0, jaw = 0;
  double fps = 0;
  ps >> frames >> e >> jaw >> fps;
  EXPECT_EQ(frames, static_cast<int>(std::ceil(duration * 30.0 - 1e-6)));
  EXPECT_EQ(e, 42);  // t2s-head-v1's blendshapes
  EXPECT_EQ(jaw, 3);
  EXPECT_EQ(fps, 30.0);

  // Live Link CSV: Timecode, BlendShapeCount, then 61 columns
  std::istringstream csv(test::read_file(d / "livelink.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, 63) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, frames);
}

TEST(Animate, HeadGlbPassesTheKhronosValidator) {
  const fs::path js = fs::path(T2S_SOURCE_DIR) / "tests" / "export" / "js";
  ASSERT_TRUE(fs::exists(js / "node_modules" / "gltf-validator")) << "run `npm ci --prefix " << js.string() << "`";
  auto r = test::run_command("cd " + q(js) + " && node validate.mjs " + q(demo_run() / "head.glb") + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(report.at("numErrors").get<int>(), 0) << r.output;
}

// three.js (GLTFLoader + AnimationMixer in headless Chromium) plays animate's head.glb: the morph
// influences it samples are the motion's blendshape weights at those times.
TEST(Animate, HeadGlbPlaysInThreeJs) {
  const fs::path js = fs::path(T2S_SOURCE_DIR) / "tests" / "export" / "js";
  ASSERT_TRUE(fs::exists(js / "node_modules" / "playwright-core")) << "run `npm ci --prefix " << js.string() << "`";
  const fs::path out = test::scratch_dir("animate-three");
  auto r = test::run_command("cd " + q(js) + " && node three-check.mjs " + q(demo_run() / "head.glb") + " 5,11 " +
                             q(out / "three.json") + " " + q(out / "head.png") + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto three = read_json(out / "three.json");
  const MotionSequence m = read_motion(demo_run() / "motion.npz");
  ASSERT_EQ(three.at("samples").size(), 2u);
  for (const auto& sample : three.at("samples")) {
    const std::size_t frame = static_cast<std::size_t>(std::lround(sample.at("time").get<double>() * m.fps));
    for (const char* name : {"mouthSmileLeft", "browInnerUp", "eyeBlinkLeft"}) {
      auto it = std::find(m.expression_names.begin(), m.expression_names.end(), name);
      ASSERT_NE(it, m.expression_names.end());
      const double want = m.expression[frame * m.num_expressions + static_cast<std::size_t>(it - m.expression_names.begin())];
      EXPECT_NEAR(sample.at("morph").at(name).get<double>(), want, 1e-3) << name << " at frame " << frame;
    }
  }
}

// One range rule for every export (motion/arkit-range.h) and one ARKit reading of the motion
// (head/arkit-weights.h): head.glb (the ICT head's 52 targets) plays livelink.csv's column of the
// same name on every frame, jawOpen from the jaw pose included, and motion.npz's coefficient where
// the motion has that channel; all in ARKit's [0, 1].
TEST(Animate, GlbCsvAndNpzCarryTheSameWeights) {
  const MotionSequence m = read_motion(demo_run() / "motion.npz");
  const test::Glb glb = test::parse_glb(test::read_file(demo_run() / "head.glb"));
  const auto& names = glb.json.at("meshes")[0].at("extras").at("targetNames");
  ASSERT_EQ(names.size(), kArkitChannels);
  std::vector<double> weights;
  for (const auto& ch : glb.json.at("animations")[0].at("channels"))
    if (ch.at("target").at("path") == "weights")
      weights = test::glb_accessor(glb, glb.json["animations"][0]["samplers"][ch.at("sampler").get<int>()].at("output").get<int>());
  const std::size_t n = names.size();
  ASSERT_EQ(weights.size(), m.frames() * n);
  std::istringstream csv(test::read_file(demo_run() / "livelink.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  }
  std::size_t t = 0, negative_before = 0, open_frames = 0;
  for (; std::getline(csv, line) && t < m.frames(); ++t) {
    std::vector<std::string> cells;
    std::istringstream r(line);
    for (std::string cell; std::getline(r, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), header.size());
    for (std::size_t k = 0; k < n; ++k) {
      const std::string name = names[k].get<std::string>();
      const auto column = std::find_if(header.begin(), header.end(), [&](const std::string& h) { return arkit_key(h) == arkit_key(name); });
      ASSERT_NE(column, header.end()) << name;
      const double in_glb = weights[t * n + k];
      EXPECT_NEAR(std::stod(cells[static_cast<std::size_t>(column - header.begin())]), in_glb, 1e-3) << name << " frame " << t;
      EXPECT_GE(in_glb, 0.0);
      EXPECT_LE(in_glb, 1.0);
      if (name == "jawOpen") open_frames += in_glb > 0.2;
      const int own = m.expression_index(name);
      if (own < 0) continue;
      const double npz = m.expression[t * m.num_expressions + static_cast<std::size_t>(own)];
      negative_before += npz < 0.0;
      EXPECT_NEAR(in_glb, npz, 1e-6) << name << " frame " << t;
    }
  }
  EXPECT_EQ(t, m.frames());
  EXPECT_EQ(negative_before, 0u);
  EXPECT_GT(open_frames, m.frames() / 20) << "the sung jaw opens the ICT head's jawOpen";
}

std::vector<float> channel(const MotionSequence& m, const std::string& name) {
  auto it = std::find(m.expression_names.begin(), m.expression_names.end(), name);
  EXPECT_NE(it, m.expression_names.end()) << name;
  const std::size_t k = static_cast<std::size_t>(it - m.expression_names.begin());
  std::vector<float> v(m.frames());
  for (std::size_t t = 0; t < m.frames(); ++t) v[t] = m.expression[t * m.num_expressions + k];
  return v;
}

double mean_over(const std::vector<float>& v, double fps, double a, double b) {
  double s = 0;
  int n = 0;
  for (std::size_t t = static_cast<std::size_t>(a * fps); t < v.size() && t < b * fps; ++t, ++n) s += v[t];
  return n ? s / n : 0.0;
}

// The paper's application: edit the motion subtitles, regenerate without reasoning.
TEST(Animate, EditedSubtitleChangesTheMotionOnlyFromTheEdit) {
  const fs::path base = test::scratch_dir("animate-edit-base");
  const fs::path edited_dir = test::scratch_dir("animate-edit-edited");
  const fs::path again_dir = test::scratch_dir("animate-edit-again");
  // The reasoned subtitles with the mouth lane emptied between 10 and 14 s (events trimmed) as the
  // base, and the same plus `mouth: smile strongly` over 10-14 s as the edit.
  std::vector<MotionSubtitle> trimmed;
  for (const auto& s : load_motion_subtitles(demo_run() / "subtitles.srt")) {
    if (s.region != Region::kMouth || s.end <= 10.0 || s.start >= 14.0) {
      trimmed.push_back(s);
      continue;
    }
    if (s.start < 10.0) trimmed.push_back({s.start, 10.0, s.region, s.description});
    if (s.end > 14.0) trimmed.push_back({14.0, s.end, s.region, s.description});
  }
  std::vector<MotionSubtitle> edited = trimmed;
  edited.push_back({10.0, 14.0, Region::kMouth, "smile strongly"});
  test::write_file(base / "base.srt", write_motion_subtitles(trimmed));
  test::write_file(base / "edited.srt", write_motion_subtitles(edited));

  const std::string common = "animate " + q(kSong) + " --lyrics " + q(kLyrics) + " --no-video --seed 7 ";
  auto r = test::run_think2sing(common + "--subtitles " + q(base / "base.srt") + " -o " + q(base));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_think2sing(common + "--subtitles " + q(base / "edited.srt") + " -o " + q(edited_dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_think2sing(common + "--subtitles " + q(base / "edited.srt") + " -o " + q(again_dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(edited_dir / "run.json").at("subtitles").at("source"), "edited");

  const MotionSequence a = read_motion(base / "motion.npz");
  const MotionSequence b = read_motion(edited_dir / "motion.npz");
  // the same inputs and seed give the same output, bit for bit
  EXPECT_EQ(test::read_file(edited_dir / "motion.npz"), test::read_file(again_dir / "motion.npz"));
  ASSERT_EQ(a.frames(), b.frames());

  // frames before the window overlap of the edit (8 s) are unchanged, bit for bit: the windows there
  // are sampled again (in the same batches as the edited ones) from the same inputs
  const std::size_t until = static_cast<std::size_t>(8.0 * a.fps);
  const std::size_t E = a.num_expressions;
  for (std::size_t t = 0; t < until; ++t) {
    for (std::size_t k = 0; k < E; ++k) ASSERT_EQ(a.expression[t * E + k], b.expression[t * E + k]) << "frame " << t;
    for (std::size_t k = 0; k < 3; ++k) ASSERT_EQ(a.neck_pose[t * 3 + k], b.neck_pose[t * 3 + k]) << "frame " << t;
  }
  // the smile rose inside the edited interval
  double before = 0, after = 0;
  for (const char* side : {"mouthSmileLeft", "mouthSmileRight"}) {
    before += mean_over(channel(a, side), a.fps, 10.5, 13.5);
    after += mean_over(channel(b, side), b.fps, 10.5, 13.5);
  }
  RecordProperty("mouth_smile_before", std::to_string(before / 2));
  RecordProperty("mouth_smile_after", std::to_string(after / 2));
  EXPECT_GT(after, before + 0.1) << "mean mouthSmile over 10.5-13.5 s: " << before / 2 << " -> " << after / 2;
}

TEST(Animate, BadModelFileIsAUserErrorAndWritesNothing) {
  const fs::path d = test::scratch_dir("animate-bad-model");
  test::write_file(d / "bad.t2s", "not a checkpoint at all");
  auto r = test::run_think2sing("animate " + q(kSong) + " --model " + q(d / "bad.t2s") + " -o " + q(d / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: cannot read '"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "motion.npz"));
}

TEST(Animate, UnreadableAudioIsAUserError) {
  const fs::path d = test::scratch_dir("animate-bad-audio");
  test::write_file(d / "song.wav", "RIFF....WAVEjunk");
  auto r = test::run_think2sing("animate " + q(d / "song.wav") + " --no-video -o " + q(d / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "motion.npz"));
}

}  // namespace
}  // namespace t2s
