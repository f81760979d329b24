// Beats and tempo of synthesised click tracks; the F-measure used to score them.
#include <gtest/gtest.h>

#include <filesystem>

#include "test-songs.h"
#include "think2sing/audio/beat-tracker.h"

namespace fs = std::filesystem;
using namespace t2s;

TEST(BeatFMeasure, CountsHitsWithinTheWindowOnce) {
  EXPECT_EQ(beat_f_measure({}, {}), 1.0);
  EXPECT_EQ(beat_f_measure({1.0}, {}), 0.0);
  EXPECT_DOUBLE_EQ(beat_f_measure({1.0, 2.0}, {1.05, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(beat_f_measure({1.0, 2.0}, {1.08, 2.0}), 2 * 0.5 * 0.5 / 1.0);
  // Two estimates near one reference: one hit. P = 1/2, R = 1.
  EXPECT_NEAR(beat_f_measure({1.0, 1.02}, {1.01}), 2 * 0.5 / 1.5, 1e-12);
}

TEST(TempoFromBeats, IgnoresOutlierIntervals) {
  EXPECT_EQ(tempo_from_beats({0.0, 0.5, 1.0}), 0.0);
  EXPECT_NEAR(tempo_from_beats({0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 3.5}), 120.0, 1e-9);
}

class ClickTrack : public ::testing::TestWithParam<double> {};

TEST_P(ClickTrack, BeatsAndTempoAreFound) {
  const double bpm = GetParam();
  const fs::path dir = fs::path(T2S_TEST_WORK) / "beats";
  fs::create_directories(dir);
  const fs::path path = dir / ("click-" + std::to_string(static_cast<int>(bpm)) + ".wav");
  const auto truth = test_songs::write_click_track(path, bpm, 30.0);
  ASSERT_FALSE(truth.empty());
  const Beats beats = track_beats_file(path);
  const double f = beat_f_measure(beats.times, truth, 0.07);
  RecordProperty("f_measure", std::to_string(f));
  RecordProperty("tempo_bpm", std::to_string(beats.tempo_bpm));
  std::printf("click %.0f BPM: F = %.3f, tempo %.2f BPM (%zu beats, %zu true)\n", bpm, f, beats.tempo_bpm,
              beats.times.size(), truth.size());
  EXPECT_GE(f, 0.9);
  EXPECT_NEAR(beats.tempo_bpm, bpm, 0.02 * bpm);
}

INSTANTIATE_TEST_SUITE_P(Tempi, ClickTrack, ::testing::Values(90.0, 120.0, 140.0));
