// Mel spectrogram, onset strength, pooling to the motion frame rate, and the feature files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "think2sing/audio/feature-extractor.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/mel-spectrogram.h"
#include "think2sing/audio/onset-strength.h"
#include "think2sing/core/error.h"

namespace fs = std::filesystem;
using namespace t2s;

TEST(MelSpectrogram, ASinePeaksInTheBandOfItsFrequency) {
  MelSpectrogram mel;
  for (double f : {300.0, 1000.0, 3000.0}) {
    std::vector<float> x(400), out(80);
    for (int i = 0; i < 400; ++i) x[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * f * i / 16000.0));
    mel.compute(x.data(), out.data());
    const int peak = static_cast<int>(std::max_element(out.begin(), out.end()) - out.begin());
    EXPECT_NEAR(mel.band_centre_hz(peak), f, 0.08 * f + 30.0) << f;
  }
  std::vector<float> silence(400, 0.0f), out(80);
  mel.compute(silence.data(), out.data());
  for (float v : out) EXPECT_FLOAT_EQ(v, kLogMelFloor);
}

TEST(OnsetStrength, RisesOnlyWhenEnergyRises) {
  OnsetStrength onset(4);
  const float quiet[4] = {-10, -10, -10, -10}, loud[4] = {-2, -2, -2, -2};
  EXPECT_EQ(onset.next(quiet), 0.0f);
  EXPECT_EQ(onset.next(quiet), 0.0f);
  EXPECT_FLOAT_EQ(onset.next(loud), 8.0f);
  EXPECT_EQ(onset.next(quiet), 0.0f);  // decay is not an onset
}

TEST(FeatureExtractor, FrameCountAndAlignmentFollowTheFrameRate) {
  for (double fps : {25.0, 30.0, 60.0, 240.0}) {
    FeatureExtractor fx(fps);
    // 2.5 s: silence, then a 220 Hz tone from 1.0 s to 2.0 s, then silence.
    std::vector<float> x(40000, 0.0f);
    for (int i = 16000; i < 32000; ++i) x[i] = static_cast<float>(0.4 * std::sin(2 * M_PI * 220.0 * i / 16000.0));
    for (std::size_t at = 0; at < x.size(); at += 3333) fx.process(x.data() + at, std::min<std::size_t>(3333, x.size() - at));
    fx.finish();
    EXPECT_EQ(fx.hops().size(), 250u);
    const FrameFeatures f = fx.take_frames();
    ASSERT_EQ(f.frames(), static_cast<std::size_t>(std::ceil(2.5 * fps)));
    EXPECT_EQ(f.log_mel.size(), f.frames() * 80);
    for (std::size_t k = 0; k < f.frames(); ++k) {
      const double t = f.time(k);
      if (t > 1.1 && t < 1.9) {
        EXPECT_NEAR(f.f0_hz[k], 220.0, 3.0) << t;
        EXPECT_GT(f.voicing[k], 0.9f) << t;
        EXPECT_NEAR(f.loudness_dbfs[k], 20 * std::log10(0.4 / std::sqrt(2.0)), 0.5) << t;
      } else if (t < 0.9 || t > 2.1) {
        EXPECT_EQ(f.f0_hz[k], 0.0f) << t;
        EXPECT_LT(f.loudness_dbfs[k], -100.0f) << t;
      }
    }
    // The strongest onset is at the tone's start.
    const auto peak = std::max_element(f.onset_strength.begin(), f.onset_strength.end()) - f.onset_strength.begin();
    EXPECT_NEAR(f.time(static_cast<std::size_t>(peak)), 1.0, std::max(1.5 / fps, 0.015));
  }
}

TEST(FrameFeatures, BinaryFileRoundTripsAndRejectsDamage) {
  FrameFeatures f;
  f.fps = 30.0;
  f.mel_bands = 3;
  for (int k = 0; k < 5; ++k) {
    for (int b = 0; b < 3; ++b) f.log_mel.push_back(k * 10.0f + b);
    f.f0_hz.push_back(k % 2 ? 0.0f : 200.0f + k);
    f.voicing.push_back(0.1f * k);
    f.loudness_dbfs.push_back(-20.0f - k);
    f.onset_strength.push_back(0.5f * k);
  }
  const std::string bytes = encode_frame_features(f);
  EXPECT_EQ(bytes.size(), 32u + 5u * 7u * 4u);
  EXPECT_EQ(bytes.substr(0, 4), "T2SF");
  const FrameFeatures g = decode_frame_features(bytes, "mem");
  EXPECT_EQ(g.fps, 30.0);
  EXPECT_EQ(g.mel_bands, 3);
  EXPECT_EQ(g.log_mel, f.log_mel);
  EXPECT_EQ(g.f0_hz, f.f0_hz);
  EXPECT_EQ(g.voicing, f.voicing);
  EXPECT_EQ(g.loudness_dbfs, f.loudness_dbfs);
  EXPECT_EQ(g.onset_strength, f.onset_strength);

  EXPECT_THROW(decode_frame_features(bytes.substr(0, bytes.size() - 4), "cut"), InputError);
  EXPECT_THROW(decode_frame_features("RIFF" + bytes.substr(4), "magic"), InputError);
  std::string v3 = bytes;
  v3[4] = 3;
  EXPECT_THROW(decode_frame_features(v3, "version"), InputError);
  std::string v2 = bytes;  // version 2 promises a fifth column this file lacks
  v2[4] = 2;
  EXPECT_THROW(decode_frame_features(v2, "version 2"), InputError);

  const fs::path dir = fs::path(T2S_TEST_WORK) / "frame-features";
  fs::create_directories(dir);
  write_frame_features(dir / "f.t2sf", f);
  EXPECT_EQ(read_frame_features(dir / "f.t2sf").f0_hz, f.f0_hz);
  EXPECT_THROW(read_frame_features(dir / "missing.t2sf"), InputError);

  const std::string csv = frame_features_csv(f);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "time_s,f0_hz,voicing,loudness_dbfs,onset_strength");
  EXPECT_NE(csv.find("\n0.0333,0.00,0.100,-21.00,0.5000\n"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
}

TEST(FrameFeatures, TheVoiceProbabilityIsAFifthColumnOfVersion2) {
  FrameFeatures f;
  f.fps = 50.0;  // 2 hops a frame
  f.mel_bands = 2;
  const std::vector<float> hops = {0.0f, 0.2f, 0.4f, 0.6f, 0.8f, 1.0f, 1.0f};
  for (int k = 0; k < 4; ++k) {
    f.log_mel.insert(f.log_mel.end(), {1.0f, 2.0f});
    for (auto* v : {&f.f0_hz, &f.voicing, &f.loudness_dbfs, &f.onset_strength}) v->push_back(0.0f);
  }
  // frame k: the hops centred in [(k - 0.5) / 50, (k + 0.5) / 50) = hops 2k - 1 and 2k
  f.voice_probability = pool_hop_values(hops, f.fps, f.frames());
  ASSERT_EQ(f.voice_probability.size(), 4u);
  EXPECT_FLOAT_EQ(f.voice_probability[0], 0.0f);
  EXPECT_FLOAT_EQ(f.voice_probability[1], 0.3f);
  EXPECT_FLOAT_EQ(f.voice_probability[3], 1.0f);
  const std::string bytes = encode_frame_features(f);
  EXPECT_EQ(bytes[4], 2);
  EXPECT_EQ(bytes.size(), 32u + 4u * 7u * 4u);
  EXPECT_EQ(decode_frame_features(bytes, "mem").voice_probability, f.voice_probability);
  const std::string csv = frame_features_csv(f);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "time_s,f0_hz,voicing,loudness_dbfs,onset_strength,voice_probability");
  f.voice_probability.pop_back();
  EXPECT_THROW(encode_frame_features(f), InternalError);
  // Above 100 fps a frame without a hop repeats the one before.
  const auto fast = pool_hop_values(hops, 200.0, 8);
  EXPECT_FLOAT_EQ(fast[1], fast[0]);
}

TEST(FramePooler, RejectsNonPositiveFrameRates) {
  EXPECT_THROW(FramePooler(0.0, 80), UserError);
  EXPECT_THROW(FramePooler(-30.0, 80), UserError);
}
