// Issue 19's jaw lines on the development set (tests/data/real/, real human singing, hand-checked
// voiced stretches, silent gaps and instrumental stretches): `animate` with the default model,
// seed 0, the recording's lyrics when known. A cappella, the jaw opening must follow the voice:
// Pearson r of the opening with the voiced indicator >= 0.5, and the mean opening in voiced frames
// >= 2x that in the gaps. With a band, the mouth must not sing along with it: the mean opening in
// the sung stretches >= 4x that in the instrumental ones, and the issue's own figure, the opening's
// std sung / instrumental >= 2. scripts/dev-set-figures.py prints the same figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>

#include "think2sing/audio/voice-detector.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/motion/motion-file.h"
#include "test-support.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kReal = fs::path(T2S_TEST_DATA) / "real";

bool inside(double t, const json& stretches) {
  for (const auto& s : stretches)
    if (t >= s[0].get<double>() && t < s[1].get<double>()) return true;
  return false;
}

MotionSequence animate(const std::string& name, const json& truth) {
  const fs::path out = test::scratch_dir("real-jaw-" + name);
  std::string args = "-q --threads 1 animate '" + (kReal / (name + ".flac")).string() + "' --seed 0 --no-video -o '" +
                     out.string() + "'";
  if (truth["lyrics_available"].get<bool>()) args += " --lyrics '" + (kReal / (name + ".txt")).string() + "'";
  const auto r = test::run_think2sing(args);
  if (r.exit_code != 0) throw std::runtime_error("animate " + name + " failed: " + r.output);
  return read_motion(out / "motion.npz");
}

struct Spread {
  double n = 0, sum = 0, sum2 = 0;
  void add(double x) { n += 1, sum += x, sum2 += x * x; }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt(std::max(0.0, sum2 / n - mean() * mean())); }
};

class RealJaw : public ::testing::TestWithParam<std::string> {};

TEST_P(RealJaw, TheJawOpensWhereTheVoiceSingsAndClosesInTheGaps) {
  const std::string name = GetParam();
  const json truth = json::parse(test::read_file(kReal / (name + ".json")));
  ASSERT_EQ(truth["accompaniment"], "a-cappella");
  const MotionSequence m = animate(name, truth);
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, voiced_sum = 0, gap_sum = 0, voiced_n = 0, gap_n = 0;
  for (std::size_t k = 0; k < m.frames(); ++k) {
    const double t = static_cast<double>(k) / m.fps, open = std::abs(m.jaw_pose[k * 3]);
    const double v = inside(t, truth["voiced"]) ? 1.0 : 0.0;
    n += 1, sx += open, sy += v, sxx += open * open, syy += v * v, sxy += open * v;
    if (v > 0) voiced_sum += open, voiced_n += 1;
    if (inside(t, truth["silence"])) gap_sum += open, gap_n += 1;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double rr = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
  ASSERT_GT(gap_n, 0);
  ASSERT_GT(voiced_n, 0);
  const double ratio = (voiced_sum / voiced_n) / std::max(gap_sum / gap_n, 1e-9);
  std::printf("%s: jaw-voicing r %.2f, opening voiced / gaps %.2f\n", name.c_str(), rr, ratio);
  EXPECT_GE(rr, 0.5) << name;
  EXPECT_GE(ratio, 2.0) << name;
}

INSTANTIATE_TEST_SUITE_P(DevelopmentSet, RealJaw,
                         ::testing::Values("nitsong070_004_ja_acappella", "nitsong070_007_ja_acappella",
                                           "vocadito01_tl_acappella", "vocadito10_en_acappella",
                                           "vocadito14_en_acappella"));

class RealBandJaw : public ::testing::TestWithParam<const char*> {};

TEST_P(RealBandJaw, TheMouthDoesNotSingAlongWithTheBand) {
  const std::string name = GetParam();
  const json truth = json::parse(test::read_file(kReal / (name + ".json")));
  ASSERT_EQ(truth["accompaniment"], "band");
  const MotionSequence m = animate(name, truth);
  Spread sung, band;
  for (std::size_t k = 0; k < m.frames(); ++k) {
    const double t = static_cast<double>(k) / m.fps, open = std::abs(m.jaw_pose[k * 3]);
    if (inside(t, truth["voiced"])) sung.add(open);
    if (inside(t, truth["instrumental"])) band.add(open);
  }
  ASSERT_GT(sung.n, 0);
  ASSERT_GT(band.n, 0);
  const double opening = sung.mean() / std::max(band.mean(), 1e-9), spread = sung.sd() / std::max(band.sd(), 1e-9);
  std::printf("%s: jaw opening sung / instrumental %.2f, std sung / instrumental %.2f\n", name.c_str(), opening, spread);
  EXPECT_GE(opening, 4.0) << name;
  // slowmotiondream (no lyrics: the audio-only mouth) fell from 5.45 to 1.94 with the thirteenth
  // retrain and was held to 1.5 for a while; with the voice detector in the analysis (issue 38) it
  // is 2.34, 2.30 with the detector's bound on the jaw stage (docs/MODEL.md, "The jaw under a band").
  EXPECT_GE(spread, 2.0) << name;
}

INSTANTIATE_TEST_SUITE_P(DevelopmentSet, RealBandJaw,
                         ::testing::Values("fishin_en_band", "slowmotiondream_en_band", "vocadito01_vibeace_tl_band",
                                           "nitsong070_007_country_ja_band"),
                         [](const auto& info) { return std::string(info.param); });

// Issue 38: a band alone gets a shut mouth. The first 10.5 s of fishin_en_band are its instrumental
// intro (the voice enters at 11.1 s; the detector never heard this recording in training). Before
// the detector's spans bounded the jaw stage the live-voice gate let the generator's jaw open on 76 %
// of these frames (mean 0.046 rad).
TEST(RealBandJaw, AnInstrumentalKeepsTheMouthShut) {
  if (!find_voice_detector()) GTEST_SKIP() << "no voice detector installed";
  MonoAudio intro = read_mono_audio(kReal / "fishin_en_band.flac");
  intro.samples.resize(static_cast<std::size_t>(10.5 * intro.sample_rate));
  const fs::path dir = test::scratch_dir("real-jaw-instrumental"), wav = dir / "fishin-intro.wav";
  write_wav(wav, intro.samples, intro.sample_rate);
  const auto r = test::run_think2sing("-q --threads 1 animate '" + wav.string() + "' --seed 0 --no-video -o '" +
                                      (dir / "run").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json analysis = json::parse(test::read_file(dir / "run" / "analysis.json"));
  EXPECT_TRUE(analysis["accompanied"].get<bool>());
  EXPECT_TRUE(analysis["voice_activity"].empty()) << analysis["voice_activity"].dump();
  const MotionSequence m = read_motion(dir / "run" / "motion.npz");
  ASSERT_GT(m.frames(), 300u);
  double widest = 0.0;
  for (std::size_t k = 0; k < m.frames(); ++k) widest = std::max(widest, std::abs(static_cast<double>(m.jaw_pose[k * 3])));
  EXPECT_LT(widest, 1e-3);
}

}  // namespace
}  // namespace t2s
