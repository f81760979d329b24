// Percentile thresholds, levels, threshold files and the silence rate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/core/error.h"

namespace fs = std::filesystem;
using namespace t2s;

TEST(Percentile, InterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2, 5}, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2, 5}, 0.75), 4.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2}, 0.25), 1.25);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.9), 7.0);
}

TEST(AcousticDescriptors, SingerPercentilesSplitLinesIntoThreeLevels) {
  std::vector<AcousticDescriptors> lines(8);
  for (int i = 0; i < 8; ++i) {
    lines[i].volume_dbfs = -30.0 + i;
    lines[i].pitch_hz = 100.0 + 10 * i;
    lines[i].rate_syllables_per_s = i == 3 ? std::nullopt : std::optional(1.0 + 0.5 * i);
  }
  const auto t = singer_thresholds(lines);
  EXPECT_DOUBLE_EQ(t.volume_dbfs.p25, -28.25);
  EXPECT_DOUBLE_EQ(t.volume_dbfs.p75, -24.75);
  discretise(lines, t);
  int low = 0, moderate = 0, high = 0;
  for (const auto& l : lines) {
    low += *l.volume == Level::kLow;
    moderate += *l.volume == Level::kModerate;
    high += *l.volume == Level::kHigh;
  }
  EXPECT_EQ(low, 2);
  EXPECT_EQ(moderate, 4);
  EXPECT_EQ(high, 2);
  EXPECT_EQ(*lines[0].pitch, Level::kLow);
  EXPECT_EQ(*lines[7].pitch, Level::kHigh);
  EXPECT_FALSE(lines[3].rate.has_value());
  EXPECT_EQ(*lines[7].rate, Level::kHigh);
}

TEST(AcousticDescriptors, CentralPitchIgnoresOctaveErrorsAndMovesSmoothlyBetweenNotes) {
  std::vector<double> f0(100, 220.0);
  for (int i = 0; i < 10; ++i) f0[i] = 110.0;   // octave-low slips
  for (int i = 10; i < 20; ++i) f0[i] = 440.0;  // octave-high slips
  EXPECT_NEAR(central_pitch_hz(f0), 220.0, 1e-9);
  // Two notes sung for nearly equal time: one more hop of either does not jump a whole note.
  std::vector<double> a(50, 196.0), b(50, 196.0);
  a.insert(a.end(), 51, 175.0);
  b.insert(b.end(), 49, 175.0);
  EXPECT_LT(std::abs(std::log2(central_pitch_hz(a) / central_pitch_hz(b))) * 12.0, 0.1);
  EXPECT_EQ(central_pitch_hz({}), 0.0);
}

TEST(AcousticDescriptors, NearlyEqualLinesAreAllModerate) {
  std::vector<AcousticDescriptors> lines(6);
  for (int i = 0; i < 6; ++i) {
    lines[i].volume_dbfs = -20.0 + 0.1 * i;
    lines[i].pitch_hz = 200.0 * (1 + 0.001 * i);
    lines[i].rate_syllables_per_s = 2.0 + 0.01 * i;
  }
  discretise(lines, singer_thresholds(lines));
  for (const auto& l : lines) {
    EXPECT_EQ(*l.volume, Level::kModerate);
    EXPECT_EQ(*l.pitch, Level::kModerate);
    EXPECT_EQ(*l.rate, Level::kModerate);
  }
}

TEST(AcousticDescriptors, ThresholdsRoundTripThroughJsonAndFiles) {
  DescriptorThresholds t;
  t.volume_dbfs = {-25, -15};
  t.pitch_hz = {150, 260};
  t.rate_syllables_per_s = {2, 4};
  auto j = thresholds_to_json(t);
  const auto back = thresholds_from_json(j, "mem");
  EXPECT_EQ(back.source, "global");
  EXPECT_EQ(back.pitch_hz.p75, 260);
  j["rate_syllables_per_s"] = {5, 4};
  EXPECT_THROW(thresholds_from_json(j, "mem"), UserError);
  j.erase("pitch_hz");
  EXPECT_THROW(thresholds_from_json(j, "mem"), UserError);

  const fs::path dir = fs::path(T2S_TEST_WORK) / "descriptors";
  fs::create_directories(dir);
  std::ofstream(dir / "model.json") << nlohmann::json{{"acoustic_thresholds", thresholds_to_json(t)}}.dump();
  EXPECT_EQ(load_thresholds(dir / "model.json").volume_dbfs.p25, -25);
  std::ofstream(dir / "bad.json") << "{";
  EXPECT_THROW(load_thresholds(dir / "bad.json"), UserError);
  EXPECT_THROW(load_thresholds(dir / "none.json"), InputError);
}

TEST(AcousticDescriptors, DescribeLineUsesVoicedLoudHopsOnly) {
  std::vector<HopFeature> hops(300);
  for (int j = 0; j < 300; ++j) {
    hops[j].loudness_dbfs = -90.0f;
    if (j >= 100 && j < 200) {
      hops[j].loudness_dbfs = j < 150 ? -20.0f : -10.0f;
      hops[j].f0_hz = j < 150 ? 200.0f : 300.0f;
      hops[j].voicing = 0.9f;
    }
  }
  hops[120].f0_hz = 0.0f;  // an unvoiced hop does not count
  hops[120].loudness_dbfs = 0.0f;
  const std::vector<Phrase> phrases = {{1.0, 2.0}};
  const auto d = describe_line(hops, phrases, -50.0, 0.5, 2.5, 5);
  ASSERT_TRUE(d.volume_dbfs && d.pitch_hz && d.rate_syllables_per_s);
  EXPECT_NEAR(*d.volume_dbfs, (49 * -20.0 + 50 * -10.0) / 99.0, 1e-4);
  // Interquartile mean in semitones of 49 x 200 Hz and 50 x 300 Hz: 25 x 200 and 26 x 300 remain.
  EXPECT_NEAR(*d.pitch_hz, std::exp2((25 * std::log2(200.0) + 26 * std::log2(300.0)) / 51), 1e-6);
  EXPECT_NEAR(d.voiced_s, 1.0, 1e-9);
  EXPECT_NEAR(*d.rate_syllables_per_s, 5.0, 1e-9);
  const auto silent = describe_line(hops, phrases, -50.0, 2.5, 3.0, 3);
  EXPECT_FALSE(silent.volume_dbfs || silent.pitch_hz || silent.rate_syllables_per_s);
}

TEST(SilenceRate, CountsUnitsAndLongGapsWithoutVocalActivity) {
  ASSERT_EQ(kMinSilentSegmentS, 2.0);
  const std::vector<Phrase> phrases = {{1.0, 3.0}, {6.0, 8.0}};
  std::vector<AnalyzedLine> lines(3);
  lines[0].start = 1.0, lines[0].end = 3.0;
  lines[1].start = 3.2, lines[1].end = 5.0;  // an instrumental "line"
  lines[2].start = 6.0, lines[2].end = 8.0;
  // segments: 3 lines and the 2 s gap [8, 10] (the 1 s gaps are breaths) -> 4;
  // non-vocal: line 2 and the final gap
  EXPECT_DOUBLE_EQ(silence_rate(lines, phrases, 10.0), 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(silence_rate(lines, phrases, 9.5), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(silence_rate({}, {}, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(silence_rate({}, {}, 0.0), 0.0);
}

TEST(Lines, SrtTextCarriesTheLevels) {
  Analysis a;
  AnalyzedLine l;
  l.start = 1.5;
  l.end = 3.25;
  l.text = "twinkle twinkle little star";
  l.descriptors.volume = Level::kHigh;
  l.descriptors.pitch = Level::kModerate;
  l.descriptors.rate = Level::kLow;
  a.lines.push_back(l);
  a.lines.push_back({4.0, 5.0, "", 0, {}});
  a.lines.back().descriptors.volume = Level::kLow;
  EXPECT_EQ(lines_srt(a),
            "1\n00:00:01,500 --> 00:00:03,250\ntwinkle twinkle little star  [volume=high pitch=moderate rate=low]\n\n"
            "2\n00:00:04,000 --> 00:00:05,000\n[volume=low]\n\n");
}
