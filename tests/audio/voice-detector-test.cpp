// The singing-voice detector's runtime: its convolutions against a direct computation, its file,
// its inputs, voice spans and the macro F (the shipped detector on real recordings:
// voice-detector-integration.cpp).
#include "think2sing/audio/voice-detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "think2sing/core/error.h"
#include "think2sing/io/npz.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

VoiceConv random_conv(int in, int out, int kernel, int dilation, std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 0.3f);
  VoiceConv c{in, out, kernel, dilation, {}, {}};
  c.weight.resize(static_cast<std::size_t>(in) * out * kernel);
  c.bias.resize(static_cast<std::size_t>(out));
  for (auto& w : c.weight) w = g(rng);
  for (auto& b : c.bias) b = g(rng);
  return c;
}

VoiceDetector small_detector() {
  std::mt19937 rng(7);
  return VoiceDetector({random_conv(kVoiceInputs, 6, 5, 1, rng), random_conv(6, 6, 3, 2, rng),
                        random_conv(6, 6, 3, 4, rng), random_conv(6, 1, 1, 1, rng)});
}

// The network written out loop by loop (zero padding, relu, residual blocks, sigmoid).
std::vector<float> direct(const VoiceDetector& d, const std::vector<float>& inputs) {
  const int t = static_cast<int>(inputs.size() / kVoiceInputs);
  std::vector<float> x = inputs;  // [t][channels]
  int width = kVoiceInputs;
  const auto& layers = d.layers();
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const VoiceConv& c = layers[l];
    std::vector<float> y(static_cast<std::size_t>(t) * c.out);
    for (int j = 0; j < t; ++j)
      for (int o = 0; o < c.out; ++o) {
        double s = c.bias[o];
        for (int k = 0; k < c.kernel; ++k) {
          const int src = j + (k - c.kernel / 2) * c.dilation;
          if (src < 0 || src >= t) continue;
          for (int i = 0; i < c.in; ++i) s += c.weight[(o * c.in + i) * c.kernel + k] * x[src * width + i];
        }
        const bool last = l + 1 == layers.size();
        float v = last ? static_cast<float>(1.0 / (1.0 + std::exp(-s))) : static_cast<float>(std::max(0.0, s));
        if (l > 0 && !last) v += x[j * width + o];
        y[j * c.out + o] = v;
      }
    x = std::move(y);
    width = c.out;
  }
  return x;
}

TEST(VoiceDetector, ItsConvolutionsAreTheDirectSums) {
  const VoiceDetector d = small_detector();
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  std::vector<float> inputs(37 * kVoiceInputs);
  for (auto& v : inputs) v = g(rng);
  const auto p = d.probabilities(inputs), want = direct(d, inputs);
  ASSERT_EQ(p.size(), 37u);
  for (std::size_t j = 0; j < p.size(); ++j) EXPECT_NEAR(p[j], want[j], 1e-5) << "hop " << j;
  // Shorter than the receptive field, and empty.
  std::vector<float> two(inputs.begin(), inputs.begin() + 2 * kVoiceInputs);
  const auto q = d.probabilities(two), q_want = direct(d, two);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(q[j], q_want[j], 1e-5);
  EXPECT_TRUE(d.probabilities({}).empty());
}

TEST(VoiceDetector, AFileRoundTripsAndABadOneIsAnInputErrorNamingIt) {
  const fs::path dir = fs::path(T2S_TEST_WORK) / "voice-detector";
  fs::create_directories(dir);
  const VoiceDetector d = small_detector();
  write_voice_detector(dir / "d.npz", d, R"({"note":"test"})");
  const VoiceDetector back = VoiceDetector::load(dir / "d.npz");
  ASSERT_EQ(back.layers().size(), d.layers().size());
  std::vector<float> inputs(20 * kVoiceInputs, 0.25f);
  EXPECT_EQ(back.probabilities(inputs), d.probabilities(inputs));

  auto arrays = read_npz(dir / "d.npz");
  const auto expect_bad = [&](const std::map<std::string, NpyArray>& a, const std::string& what) {
    write_npz(dir / "bad.npz", a);
    try {
      VoiceDetector::load(dir / "bad.npz");
      ADD_FAILURE() << "loaded a detector with " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.npz"), std::string::npos) << e.what();
    }
  };
  auto no_format = arrays;
  no_format.erase("format");
  expect_bad(no_format, "no format");
  auto wrong_shape = arrays;
  wrong_shape["layers"] = npy_float32({4, 4}, {kVoiceInputs, 6, 5, 1, 6, 6, 3, 2, 6, 6, 3, 4, 6, 2, 1, 1});
  expect_bad(wrong_shape, "an output of two channels");
  auto short_weight = arrays;
  short_weight["layer1.weight"] = npy_float32({3}, {1, 2, 3});
  expect_bad(short_weight, "a short weight");
  auto nan_weight = arrays;
  std::vector<float> w = nan_weight["layer0.weight"].to_float("w");
  w[5] = std::nanf("");
  nan_weight["layer0.weight"] = npy_float32({6, kVoiceInputs, 5}, w);
  expect_bad(nan_weight, "a NaN weight");
  std::ofstream(dir / "text.npz") << "not a zip";
  EXPECT_THROW(VoiceDetector::load(dir / "text.npz"), InputError);
}

TEST(VoiceDetector, InputsAreRelativeToTheRecordingsLoudLevel) {
  std::vector<HopFeature> hops(10);
  std::vector<float> mel(10 * kVoiceMelBands), louder(mel.size());
  for (std::size_t j = 0; j < hops.size(); ++j) {
    hops[j].f0_hz = j % 2 ? 440.0f : 0.0f;
    hops[j].voicing = j % 2 ? 0.9f : 0.1f;
    for (int b = 0; b < kVoiceMelBands; ++b) {
      mel[j * kVoiceMelBands + b] = -10.0f + 0.1f * static_cast<float>(j) - 0.05f * b;
      louder[j * kVoiceMelBands + b] = mel[j * kVoiceMelBands + b] + 3.0f;  // the same song 13 dB louder
    }
  }
  const auto x = voice_detector_inputs(hops, mel), y = voice_detector_inputs(hops, louder);
  ASSERT_EQ(x.size(), 10u * kVoiceInputs);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], 1e-5);
  EXPECT_FLOAT_EQ(x[1 * kVoiceInputs + kVoiceMelBands + 1], 1.0f);  // log2(440 / 220)
  EXPECT_FLOAT_EQ(x[0 * kVoiceInputs + kVoiceMelBands + 1], 0.0f);  // unpitched
  EXPECT_FLOAT_EQ(x[1 * kVoiceInputs + kVoiceMelBands], 0.9f);
  EXPECT_THROW(voice_detector_inputs(hops, std::vector<float>(5)), InternalError);
}

TEST(VoiceDetector, SpansFollowTheProbabilityWithHysteresis) {
  std::vector<float> p(1000, 0.05f);
  for (int j = 100; j < 300; ++j) p[j] = 0.9f;
  for (int j = 310; j < 400; ++j) p[j] = 0.8f;  // a 0.1 s dip: one span with the one before
  for (int j = 600; j < 610; ++j) p[j] = 0.95f;  // 0.1 s: too short to stand
  for (int j = 700; j < 900; ++j) p[j] = j % 20 < 15 ? 0.7f : 0.42f;  // wobbles above `off`
  const auto spans = voice_spans(p);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_NEAR(spans[0].start, 1.0, 0.1);
  EXPECT_NEAR(spans[0].end, 4.0, 0.1);
  EXPECT_NEAR(spans[1].start, 7.0, 0.1);
  EXPECT_NEAR(spans[1].end, 9.0, 0.1);
  EXPECT_TRUE(voice_spans(std::vector<float>(500, 0.1f)).empty());
}

TEST(VoiceDetector, MacroFScoresBothClasses) {
  const std::vector<std::uint8_t> truth = {1, 1, 1, 1, 0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(voice_macro_f(truth, truth), 1.0);
  const std::vector<std::uint8_t> all(8, 1);
  EXPECT_NEAR(voice_macro_f(all, truth), 0.5 * (2.0 * 4 / (8 + 4)), 1e-12);  // voice F 2/3, no-voice F 0
  const std::vector<std::uint8_t> half = {1, 1, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(voice_macro_f(half, truth), 0.5 * (4.0 / 6.0 + 8.0 / 10.0), 1e-12);
}

}  // namespace
}  // namespace t2s
