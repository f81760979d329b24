// The shipped singing-voice detector on the development set's real recordings (tests/data/real):
// against the annotated voiced stretches, its voice activity must beat the hand-made cue it
// replaces (vocal activity: voicing and energy) on the band recordings, by the margin measured when
// it was shipped (docs/VOICE.md), and the analysis must keep the voice a cappella.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "think2sing/audio/analysis.h"
#include "think2sing/audio/voice-detector.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

const fs::path kReal = fs::path(T2S_TEST_DATA) / "real";

std::vector<std::uint8_t> hops_inside(const std::vector<std::pair<double, double>>& spans, std::size_t hops) {
  std::vector<std::uint8_t> out(hops, 0);
  for (const auto& [a, b] : spans)
    for (auto j = static_cast<std::size_t>(std::max(0.0, a * 100)); j < hops && static_cast<double>(j) < b * 100; ++j)
      out[j] = 1;
  return out;
}

struct Scores {
  double detector = 0.0, hand_made = 0.0;
  double phrases = 0.0;  // of the analysis' phrases with the detector installed
};

Scores macro_f(const std::string& name) {
  const auto truth = nlohmann::json::parse(read_text_file(kReal / (name + ".json")));
  std::vector<std::pair<double, double>> voiced;
  for (const auto& s : truth["voiced"]) voiced.emplace_back(s[0].get<double>(), s[1].get<double>());
  const Analysis a = analyze_audio(kReal / (name + ".flac"));
  AnalysisOptions none;
  none.voice_detector = "none";
  const Analysis hand = analyze_audio(kReal / (name + ".flac"), none);
  const auto spans = [](const std::vector<Phrase>& p) {
    std::vector<std::pair<double, double>> s;
    for (const auto& x : p) s.emplace_back(x.start, x.end);
    return s;
  };
  const auto want = hops_inside(voiced, a.hops.size());
  return {voice_macro_f(hops_inside(spans(a.voice_activity), a.hops.size()), want),
          voice_macro_f(hops_inside(spans(hand.phrases), hand.hops.size()), want),
          voice_macro_f(hops_inside(spans(a.phrases), a.hops.size()), want)};
}

TEST(VoiceDetectorOnRealRecordings, BeatsTheHandMadeCueUnderABandAndKeepsTheVoiceAlone) {
  if (!find_voice_detector()) GTEST_SKIP() << "no voice detector installed";
  double detector = 0.0, hand_made = 0.0;
  int n = 0;
  for (const char* name : {"fishin_en_band", "slowmotiondream_en_band", "vocadito01_vibeace_tl_band",
                           "nitsong070_004_vibeace_ja_band", "nitsong070_007_country_ja_band",
                           "vocadito01_sugarplum_tl_band", "nitsong070_004_hungarian_ja_band",
                           "vocadito01_country_tl_band"}) {
    const Scores s = macro_f(name);
    std::printf("%s: voice macro F %.3f (vocal activity %.3f)\n", name, s.detector, s.hand_made);
    detector += s.detector;
    hand_made += s.hand_made;
    ++n;
  }
  detector /= n;
  hand_made /= n;
  std::printf("band recordings: mean voice macro F %.3f (vocal activity %.3f)\n", detector, hand_made);
  // Shipped (docs/VOICE.md): 0.641 against 0.465.
  EXPECT_GE(detector, hand_made + 0.12);
  EXPECT_GE(detector, 0.6);
  // Unaccompanied the phrases stay voicing and energy's (which find these voices better than the
  // detector, which never heard them): the analysis must not lose the voice there.
  for (const char* name : {"nitsong070_004_ja_acappella", "vocadito01_tl_acappella"}) {
    const Scores s = macro_f(name);
    std::printf("%s: phrases' voice macro F %.3f, the detector's %.3f\n", name, s.phrases, s.detector);
    EXPECT_GE(s.phrases, 0.85) << name;
    EXPECT_GE(s.detector, 0.65) << name;  // shipped: 0.82, 0.74
  }
}

}  // namespace
}  // namespace t2s
