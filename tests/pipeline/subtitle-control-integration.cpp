// Issue 18's acceptance: motion subtitles steer the face. On a real recording with a band
// (tests/data/real/, not Festival-sung), the same audio and seed, one 6 s block of subtitles edited
// each way through `animate --subtitles`: the edited block moves the way each edit asks, by a
// margin a user sees, and frames more than one window away from the block do not change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "think2sing/eval/subtitle-adherence.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"
#include "test-support.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

// A real band recording of the development set (tests/data/real/SOURCES.md): "Let's Go Fishin'" by
// Karissa Hobbs, CC BY 3.0; the voice sings from 11.1 s.
const fs::path kSong = fs::path(T2S_SOURCE_DIR) / "tests" / "data" / "real" / "fishin_en_band.flac";
constexpr double kBlockStart = 12.0, kBlockEnd = 18.0;  // seconds: the edited block, where the voice sings
constexpr double kWindowSeconds = 4.0;                 // the default model's window (120 frames at 30 fps)

// Motion of the song with one subtitle "REGION: DESCRIPTION" over [start, end) s (default the
// block), made once per edit.
const MotionSequence& animated(const std::string& subtitle, int start = static_cast<int>(kBlockStart),
                               int end = static_cast<int>(kBlockEnd)) {
  static std::map<std::string, MotionSequence> cache;
  const std::string key = subtitle + "@" + std::to_string(start) + "-" + std::to_string(end);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  // One scratch folder per test and edit: ctest runs the tests of this file as parallel processes.
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = test::scratch_dir(std::string("subtitle-control/") + info->name() + "-" + std::to_string(cache.size()));
  char srt[256];
  std::snprintf(srt, sizeof srt, "1\n00:00:%02d,000 --> 00:00:%02d,000\n%s\n", start, end, subtitle.c_str());
  test::write_file(dir / "edit.srt", srt);
  const auto r = test::run_think2sing("-q animate '" + kSong.string() + "' --subtitles '" + (dir / "edit.srt").string() +
                                      "' --seed 0 --no-video -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return cache.emplace(key, r.exit_code == 0 ? read_motion(dir / "out" / "motion.npz") : MotionSequence{}).first->second;
}

// Mean over frames [a, b) s of the mean of the named expression coefficients (e.g. both mouthSmile
// sides), or of neck axis `axis` in degrees when `names` is empty.
double block_mean(const MotionSequence& m, std::initializer_list<const char*> names, double a, double b, int axis = -1) {
  const std::size_t fa = static_cast<std::size_t>(a * m.fps), fb = std::min(m.frames(), static_cast<std::size_t>(b * m.fps));
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t t = fa; t < fb; ++t) {
    if (axis >= 0) {
      sum += m.neck_pose[t * 3 + static_cast<std::size_t>(axis)] * 180.0 / M_PI;
      ++n;
      continue;
    }
    for (const char* name : names) {
      const auto it = std::find(m.expression_names.begin(), m.expression_names.end(), name);
      if (it == m.expression_names.end()) {
        ADD_FAILURE() << "no expression " << name;
        return 0.0;
      }
      sum += m.expression[t * m.num_expressions + static_cast<std::size_t>(it - m.expression_names.begin())];
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double difference(const char* a, const char* b, std::initializer_list<const char*> names, int axis = -1,
                  int start = static_cast<int>(kBlockStart), int end = static_cast<int>(kBlockEnd)) {
  const double d = block_mean(animated(a, start, end), names, start, end, axis) -
                   block_mean(animated(b, start, end), names, start, end, axis);
  std::printf("'%s' - '%s' (%d-%d s): %.3f\n", a, b, start, end, d);
  return d;
}

TEST(SubtitleControl, EachEditMovesItsRegionTheWayItAsks) {
  ASSERT_TRUE(fs::exists(kSong)) << kSong;
  EXPECT_GE(difference("mouth: smile strongly", "mouth: frown strongly", {"mouthSmileLeft", "mouthSmileRight"}), 0.30);
  EXPECT_GE(difference("mouth: smile strongly", "mouth: smile slightly", {"mouthSmileLeft", "mouthSmileRight"}), 0.20);
  EXPECT_GE(difference("eyebrows: raise strongly", "eyebrows: lower strongly", {"browInnerUp"}), 0.30);
  EXPECT_GE(difference("eyes: The eyes close.", "eyes: The eyes widen.", {"eyeBlinkLeft", "eyeBlinkRight"}), 0.50);
  EXPECT_GE(difference("neck: The head turns left", "neck: The head turns right", {}, /*yaw*/ 1), 10.0);
}

// Issue 39 item 4: strongly - slightly is a step in every kind that takes an intensity word. The
// measured steps (scripts/intensity-steps.py real; docs/RESULTS.md "Intensity words: the height
// step") on this recording: smile 0.447, frown 0.366, brows lower 0.188, brows raise 0.195 over 2 s
// (a brow raise's subtitles in the corpus last 1.1 s, median; over the 6 s block 0.108).
TEST(SubtitleControl, StronglyIsAStepAboveSlightlyInEveryKind) {
  ASSERT_TRUE(fs::exists(kSong)) << kSong;
  EXPECT_GE(difference("mouth: smile strongly", "mouth: smile slightly", {"mouthSmileLeft", "mouthSmileRight"}), 0.30);
  EXPECT_GE(difference("mouth: frown strongly", "mouth: frown slightly", {"mouthFrownLeft", "mouthFrownRight"}), 0.25);
  EXPECT_GE(difference("eyebrows: lower strongly", "eyebrows: lower slightly", {"browDownLeft", "browDownRight"}), 0.12);
  EXPECT_GE(difference("eyebrows: raise strongly", "eyebrows: raise slightly",
                       {"browInnerUp", "browOuterUpLeft", "browOuterUpRight"}, -1, 12, 14),
            0.12);
}

// Frames more than one window from the edited block are the same whatever the edit asks.
TEST(SubtitleControl, EditsStayLocal) {
  ASSERT_TRUE(fs::exists(kSong)) << kSong;
  const MotionSequence& a = animated("mouth: smile strongly");
  const MotionSequence& b = animated("mouth: frown strongly");
  ASSERT_EQ(a.frames(), b.frames());
  ASSERT_GT(a.frames(), static_cast<std::size_t>((kBlockEnd + kWindowSeconds + 1.0) * a.fps));
  double worst = 0.0;
  for (std::size_t t = 0; t < a.frames(); ++t) {
    const double s = static_cast<double>(t) / a.fps;
    if (s > kBlockStart - kWindowSeconds && s < kBlockEnd + kWindowSeconds) continue;
    for (std::size_t j = 0; j < a.num_expressions; ++j)
      worst = std::max(worst, std::abs(static_cast<double>(a.expression[t * a.num_expressions + j] - b.expression[t * b.num_expressions + j])));
  }
  EXPECT_LE(worst, 0.05);
}

// The round trip a user makes: 24 hand-written subtitles over every region -> animate --subtitles
// -> the annotator finds the same events in the motion (event F1, IoU >= 0.3, same meaning and
// intensity). Extra events where no subtitle asks for one count against precision.
constexpr const char* kRoundTrip = R"(eyebrows: raise strongly | 1.0 3.0
eyebrows: lower strongly | 5.0 7.0
eyebrows: raise slightly | 9.0 11.0
eyebrows: lower strongly | 13.5 15.5
eyebrows: raise strongly | 18.0 20.0
eyebrows: raise slightly | 23.0 25.0
eyes: The eyes close. | 2.0 3.0
eyes: The eyes widen. | 6.0 7.5
eyes: The eyes squint. | 10.0 11.5
eyes: The eyes close. | 14.0 15.0
eyes: The eyes widen. | 19.0 20.5
eyes: The eyes squint. | 24.0 25.5
mouth: smile strongly | 0.5 3.0
mouth: frown slightly | 4.5 7.0
mouth: smile slightly | 8.5 11.0
mouth: frown strongly | 12.5 15.0
mouth: smile strongly | 17.0 20.0
mouth: frown slightly | 22.0 25.0
neck: The head turns left | 1.0 4.0
neck: The head tilts right | 6.0 9.0
neck: The head turns right | 11.0 14.0
neck: The head tilts left | 16.0 19.0
neck: The head lifts | 21.0 24.0
neck: The head turns left | 25.5 28.0
)";

std::string srt_of(const std::string& table) {
  std::string out;
  int n = 0;
  std::size_t pos = 0;
  while (pos < table.size()) {
    const std::size_t nl = std::min(table.find('\n', pos), table.size());
    const std::string line = table.substr(pos, nl - pos);
    pos = nl + 1;
    const std::size_t bar = line.find(" | ");
    if (bar == std::string::npos) continue;
    double a = 0, b = 0;
    std::sscanf(line.c_str() + bar + 3, "%lf %lf", &a, &b);
    auto stamp = [](double t) {
      char buf[32];
      const int ms = static_cast<int>(std::lround(t * 1000));
      std::snprintf(buf, sizeof buf, "00:00:%02d,%03d", ms / 1000, ms % 1000);
      return std::string(buf);
    };
    out += std::to_string(++n) + "\n" + stamp(a) + " --> " + stamp(b) + "\n" + line.substr(0, bar) + "\n\n";
  }
  return out;
}

// One sample says little, so three seeds' mean is asserted, against issue 18's 0.8. The shipped model
// (the twelfth retrain at its shipped guidance) scores 0.875 on each seed (the mouth matches 3 of its
// 6): two of the asked singing smiles lie in fishin's instrumental stretches, where the live-voice jaw
// stage shuts the jaw, so they come out closed-lipped (docs/MODEL.md, "The jaw under a band"; at its
// first guidance 0.852, the neck matching 5 of 6).
TEST(SubtitleControl, TheAnnotatorFindsTheHandWrittenSubtitlesInTheMotion) {
  ASSERT_TRUE(fs::exists(kSong)) << kSong;
  const fs::path dir = test::scratch_dir("subtitle-round-trip");
  test::write_file(dir / "asked.srt", srt_of(kRoundTrip));
  const auto asked = load_motion_subtitles(dir / "asked.srt");
  ASSERT_EQ(asked.size(), 24u);
  double sum = 0.0;
  const int seeds = 3;
  for (int seed = 0; seed < seeds; ++seed) {
    const fs::path out = dir / ("seed-" + std::to_string(seed));
    const auto r = test::run_think2sing("-q animate '" + kSong.string() + "' --subtitles '" + (dir / "asked.srt").string() +
                                        "' --seed " + std::to_string(seed) + " --no-video -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const MotionSequence motion = read_motion(out / "motion.npz");
    const auto head = load_head_model(motion.head_model);
    const SubtitleAdherence a = subtitle_adherence(*head, motion, asked);
    for (Region region : kAllRegions) {
      const auto& c = a.counts[static_cast<std::size_t>(region)];
      std::printf("seed %d %s: asked %d, annotated %d, matched %d, F1 %.3f\n", seed, std::string(region_name(region)).c_str(),
                  c.truth, c.predicted, c.matched, c.f1());
    }
    ASSERT_TRUE(a.mean_f1().has_value());
    std::printf("seed %d: mean event F1 %.3f\n", seed, *a.mean_f1());
    sum += *a.mean_f1();
  }
  RecordProperty("mean_event_f1", std::to_string(sum / seeds));
  EXPECT_GE(sum / seeds, 0.80);
}

}  // namespace
}  // namespace t2s
