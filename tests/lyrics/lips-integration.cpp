// The mouth sings the words on real singing (tests/data/real, SOURCES.md): `think2sing animate`
// with the nitech recordings' word-timed LRC and plain lyrics, scored by `think2sing lips` against
// the phone labels their source ships (NAME.phones). Also the user errors of the lyrics' side.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test-support.h"
#include "think2sing/motion/motion-file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kReal = fs::path(T2S_TEST_DATA) / "real";
const std::string kBin = T2S_BINARY;

json lips(const std::string& name, const std::string& lyrics, const std::string& extra = "") {
  const fs::path out = t2s::test::scratch_dir("lips-" + name + "-" + fs::path(lyrics).extension().string().substr(1) + (extra.empty() ? "" : "-audio"));
  const auto a = t2s::test::run_command(kBin + " -q animate '" + (kReal / (name + ".flac")).string() + "' --lyrics '" +
                                        (kReal / lyrics).string() + "' --no-video " + extra + " -o '" + out.string() + "'");
  EXPECT_EQ(a.exit_code, 0) << a.output;
  const auto l = t2s::test::run_command(kBin + " lips '" + (out / "motion.npz").string() + "' --phones '" +
                                        (kReal / (name + ".phones")).string() + "' --json '" + (out / "lips.json").string() + "'");
  EXPECT_EQ(l.exit_code, 0) << l.output;
  if (a.exit_code || l.exit_code) return {};
  return json::parse(t2s::test::read_file(out / "lips.json"));
}

}  // namespace

// Measured (docs/MODEL.md "The mouth sings the words"): 004 word-timed 17/18 closed, rounded/spread
// 5.7, open/close 1.95; 007 2/2, 94, 2.39: the bars (closure 0.9, 2, 1.5).
TEST(RealLips, WordTimedSingingClosesOnBilabialsRoundsAndOpens) {
  for (const std::string name : {"nitsong070_004_ja_acappella", "nitsong070_007_ja_acappella"}) {
    const json m = lips(name, name + ".lrc");
    ASSERT_FALSE(m.is_null());
    EXPECT_GE(m["bilabial_closure"].get<double>(), 0.9) << name;
    EXPECT_GE(m["rounded_spread"].get<double>(), 2.0) << name;
    EXPECT_GE(m["open_close"].get<double>(), 1.5) << name;
    EXPECT_GE(m["jaw_open_peak_median"].get<double>(), 0.3) << name;
  }
}

// The same voice under a band (a constructed mix, SOURCES.md): with word times the mouth still sings
// the words (measured with the model before the lips retrain: 14/18 closed, 6.4, 1.85, JawOpen peak
// 0.63) and the jaw moves inside the lines, not with the band between them (std 4.8x inside the lines).
TEST(RealLips, WordTimedSingingUnderABandStillSings) {
  const std::string name = "nitsong070_004_vibeace_ja_band";
  const json m = lips(name, name + ".lrc");
  ASSERT_FALSE(m.is_null());
  EXPECT_GE(m["bilabial_closure"].get<double>(), 0.7);
  EXPECT_GE(m["rounded_spread"].get<double>(), 2.0);
  EXPECT_GE(m["open_close"].get<double>(), 1.5);
  EXPECT_GE(m["jaw_open_peak_median"].get<double>(), 0.3);
  const t2s::MotionSequence motion = t2s::read_motion(t2s::test::scratch_path("lips-" + name + "-lrc") / "motion.npz");
  const json ann = json::parse(t2s::test::read_file(kReal / (name + ".json")));
  std::vector<double> in, out;
  for (std::size_t t = 0; t < motion.frames(); ++t) {
    const double time = t / motion.fps;
    bool inside = false;
    for (const auto& l : ann["lines"]) inside |= time >= l["start"].get<double>() && time <= l["end"].get<double>();
    (inside ? in : out).push_back(motion.jaw_pose[3 * t]);
  }
  auto sd = [](const std::vector<double>& v) {
    double mean = 0, ss = 0;
    for (double x : v) mean += x / v.size();
    for (double x : v) ss += (x - mean) * (x - mean) / v.size();
    return std::sqrt(ss);
  };
  ASSERT_GT(out.size(), 30u);
  EXPECT_GE(sd(in), 3.0 * sd(out)) << in.size() << " frames in the lines, " << out.size() << " outside";
}

TEST(RealLips, PlainLyricsStillSingAndTheAudioMouthDoesNot) {
  const std::string name = "nitsong070_004_ja_acappella";
  const json sung = lips(name, name + ".txt");
  const json audio = lips(name, name + ".txt", "--audio-mouth");
  ASSERT_FALSE(sung.is_null());
  ASSERT_FALSE(audio.is_null());
  EXPECT_GE(sung["bilabial_closure"].get<double>(), 0.7);
  EXPECT_GE(sung["rounded_spread"].get<double>(), 2.0);
  EXPECT_GE(sung["open_close"].get<double>(), 1.5);
  // What the layer adds over the audio-driven mouth, measured on the same song. Since the thirteenth
  // retrain (a corpus whose performer sings) the generator's own mouth rounds too (rounded/spread 0.44
  // -> 3.3, open/close 1.04 -> 1.10, closure 11/18), so the layer is held to more than the audio, not to
  // a fixed bar: 6.4 / 1.63 / 15 of 18 here.
  EXPECT_GT(sung["rounded_spread"].get<double>(), 1.5 * audio["rounded_spread"].get<double>());
  EXPECT_GT(sung["open_close"].get<double>(), audio["open_close"].get<double>() + 0.3);
  EXPECT_GT(sung["bilabial_closure"].get<double>(), audio["bilabial_closure"].get<double>());
  EXPECT_LT(audio["open_close"].get<double>(), 1.3);
}

TEST(LyricsErrors, AWordWithoutPhonemesWarnsByNameAndOutOfOrderWordTimesAreExit2) {
  const fs::path dir = t2s::test::scratch_dir("lyrics-errors");
  t2s::test::write_file(dir / "kanji.txt", "春が来た はるがきた\n");
  const auto w = t2s::test::run_command(kBin + " analyze '" + (kReal / "nitsong070_007_ja_acappella.flac").string() +
                                        "' --lyrics '" + (dir / "kanji.txt").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(w.exit_code, 0) << w.output;
  EXPECT_NE(w.output.find("no phonemes for '春が来た'"), std::string::npos) << w.output;
  const json a = json::parse(t2s::test::read_file(dir / "out" / "analysis.json"));
  EXPECT_EQ(a["unknown_words"], json::array({"春が来た"}));
  EXPECT_EQ(a["language"], "ja");
  ASSERT_FALSE(a["phonemes"].empty());
  for (const auto& p : a["phonemes"]) EXPECT_EQ(p["word"], 2);  // only the kana word has phonemes
  t2s::test::write_file(dir / "back.lrc", "[00:01.00]<00:01.00>one <00:02.00>two\n[00:03.00]<00:03.50>three <00:03.20>four\n");
  const auto e = t2s::test::run_command(kBin + " analyze '" + (kReal / "nitsong070_007_ja_acappella.flac").string() +
                                        "' --lyrics '" + (dir / "back.lrc").string() + "' -o '" + (dir / "out2").string() + "'");
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_NE(e.output.find("back.lrc:2: word time tag '<00:03.20>'"), std::string::npos) << e.output;
  EXPECT_FALSE(fs::exists(dir / "out2" / "analysis.json"));
}

// The subtitles keep the mouth's expression on top of the articulation: the same word-timed real
// line with `mouth: smile strongly` and with `mouth: frown strongly` over its second line.
TEST(RealLips, SubtitlesStillSmileOrFrownWhileTheMouthSings) {
  const std::string name = "nitsong070_007_ja_acappella";
  const fs::path dir = t2s::test::scratch_dir("lips-smile");
  double expression[2] = {0.0, 0.0};
  const char* asked[2] = {"smile strongly", "frown strongly"};
  for (int i = 0; i < 2; ++i) {
    const fs::path srt = dir / (std::string(i ? "frown" : "smile") + ".srt");
    t2s::test::write_file(srt, std::string("1\n00:00:10,250 --> 00:00:19,270\nmouth: ") + asked[i] + "\n");
    const fs::path out = dir / (i ? "frown" : "smile");
    const auto a = t2s::test::run_command(kBin + " -q animate '" + (kReal / (name + ".flac")).string() + "' --lyrics '" +
                                          (kReal / (name + ".lrc")).string() + "' --subtitles '" + srt.string() +
                                          "' --no-video -o '" + out.string() + "'");
    ASSERT_EQ(a.exit_code, 0) << a.output;
    const t2s::MotionSequence m = t2s::read_motion(out / "motion.npz");
    const int sl = m.expression_index("mouthSmileLeft"), sr = m.expression_index("mouthSmileRight"),
              fl = m.expression_index("mouthFrownLeft"), fr = m.expression_index("mouthFrownRight");
    ASSERT_TRUE(sl >= 0 && sr >= 0 && fl >= 0 && fr >= 0);
    int n = 0;
    for (std::size_t k = 0; k < m.frames(); ++k) {
      const double t = double(k) / m.fps;
      if (t < 11.0 || t > 18.5) continue;
      const float* e = m.expression.data() + k * m.num_expressions;
      expression[i] += 0.5 * (e[sl] + e[sr]) - 0.5 * (e[fl] + e[fr]);
      ++n;
    }
    expression[i] /= n;
    // and the mouth still sings under either
    const auto l = t2s::test::run_command(kBin + " lips '" + (out / "motion.npz").string() + "' --phones '" +
                                          (kReal / (name + ".phones")).string() + "' --json '" + (out / "lips.json").string() + "'");
    ASSERT_EQ(l.exit_code, 0) << l.output;
    const json lips = json::parse(t2s::test::read_file(out / "lips.json"));
    EXPECT_GE(lips["rounded_spread"].get<double>(), 2.0) << asked[i];
    EXPECT_GE(lips["open_close"].get<double>(), 1.5) << asked[i];
  }
  RecordProperty("smile_minus_frown", std::to_string(expression[0] - expression[1]));
  EXPECT_GE(expression[0] - expression[1], 0.3);
}
