// Decoding, downmix, resampling and the error cases of the audio input.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "think2sing/audio/analysis.h"
#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/core/error.h"

namespace fs = std::filesystem;
using namespace t2s;

namespace {

fs::path work_dir() {
  const fs::path dir = fs::path(T2S_TEST_WORK) / "audio-decoder";
  fs::create_directories(dir);
  return dir;
}

// Writes `channels` x `frames` float samples given by f(channel, frame) at `rate`.
template <typename F>
fs::path write_audio(const std::string& name, int rate, int channels, int frames, F f,
                     int format = SF_FORMAT_WAV | SF_FORMAT_PCM_16) {
  const fs::path path = work_dir() / name;
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  EXPECT_NE(file, nullptr) << sf_strerror(nullptr);
  std::vector<float> data(static_cast<std::size_t>(frames) * channels);
  for (int i = 0; i < frames; ++i) {
    for (int c = 0; c < channels; ++c) data[static_cast<std::size_t>(i) * channels + c] = f(c, i);
  }
  sf_writef_float(file, data.data(), frames);
  sf_close(file);
  return path;
}

std::vector<float> decode_all(const fs::path& path, std::size_t block = 1000) {
  AudioDecoder d(path);
  std::vector<float> all, b;
  while (d.read_mono(b, block)) all.insert(all.end(), b.begin(), b.end());
  return all;
}

void expect_input_error(const fs::path& path, const std::string& fragment) {
  try {
    AudioDecoder d(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path.string());
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(AudioDecoder, ReadsInfoAndDownmixesStereoInBlocks) {
  const int rate = 22050, frames = 5000;
  const auto path = write_audio("stereo.wav", rate, 2, frames, [](int c, int i) {
    return c == 0 ? 0.5f * std::sin(0.01f * i) : 0.25f;
  });
  AudioDecoder d(path);
  EXPECT_EQ(d.info().sample_rate, rate);
  EXPECT_EQ(d.info().channels, 2);
  EXPECT_EQ(d.info().frames, frames);
  EXPECT_NE(d.info().format.find("WAV"), std::string::npos);
  const auto mono = decode_all(path, 777);
  ASSERT_EQ(mono.size(), static_cast<std::size_t>(frames));
  for (int i : {0, 100, 4321, 4999}) EXPECT_NEAR(mono[i], 0.5 * (0.5 * std::sin(0.01 * i) + 0.25), 1e-3);
}

TEST(AudioDecoder, OppositeChannelsCancel) {
  const auto path = write_audio("antiphase.wav", 16000, 2, 1600, [](int c, int i) {
    return (c == 0 ? 0.5f : -0.5f) * std::sin(0.05f * i);
  });
  for (float x : decode_all(path)) EXPECT_NEAR(x, 0.0f, 1e-4);
}

TEST(AudioDecoder, MissingEmptyTruncatedAndNonAudioFilesAreInputErrors) {
  expect_input_error(work_dir() / "does-not-exist.wav", "no such file");
  const fs::path empty = work_dir() / "empty.wav";
  std::ofstream(empty).close();
  expect_input_error(empty, "file is empty");

  const auto good = write_audio("whole.wav", 16000, 1, 1600, [](int, int i) { return 0.1f * std::sin(0.1f * i); });
  std::string bytes(20, '\0');
  std::ifstream(good, std::ios::binary).read(bytes.data(), 20);
  const fs::path truncated = work_dir() / "truncated-header.wav";
  std::ofstream(truncated, std::ios::binary).write(bytes.data(), 20);
  expect_input_error(truncated, "not a readable audio file");

  const fs::path text = work_dir() / "lyrics.mp3";
  std::ofstream(text) << "this is not audio\n";
  expect_input_error(text, "not a readable audio file");
  expect_input_error(work_dir(), "directory");
}

TEST(AudioDecoder, RejectsSampleRatesOutsideTheSupportedRange) {
  const auto low = write_audio("4k.wav", 4000, 1, 400, [](int, int) { return 0.0f; });
  expect_input_error(low, "sample rate 4000 Hz");
  // 8 kHz and 192 kHz are accepted.
  const auto r8 = write_audio("8k.wav", 8000, 1, 800, [](int, int) { return 0.0f; });
  const auto r192 = write_audio("192k.wav", 192000, 1, 1920, [](int, int) { return 0.0f; });
  EXPECT_EQ(AudioDecoder(r8).info().sample_rate, 8000);
  EXPECT_EQ(AudioDecoder(r192).info().sample_rate, 192000);
}

TEST(AudioDecoder, DataCutShortAfterTheHeaderDecodesWhatIsThere) {
  const auto good = write_audio("long.wav", 16000, 1, 16000, [](int, int i) { return 0.3f * std::sin(0.2f * i); });
  const auto size = fs::file_size(good);
  const fs::path cut = work_dir() / "cut-data.wav";
  fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size / 2);
  testing::internal::CaptureStderr();
  const auto samples = decode_all(cut);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_GT(samples.size(), 7000u);
  EXPECT_LT(samples.size(), 9000u);
  // The header said 1 s: the user is told what was really there.
  const std::string real = fmt::format("holds {:.3f} s", samples.size() / 16000.0);
  EXPECT_NE(err.find("the header promises 1.000 s"), std::string::npos) << err;
  EXPECT_NE(err.find(real), std::string::npos) << err;
  // A whole file says nothing.
  testing::internal::CaptureStderr();
  decode_all(good);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Resampler, ConvertsLengthAndKeepsFrequency) {
  for (int rate : {8000, 44100, 96000}) {
    Resampler r(rate, kAnalysisSampleRate);
    std::vector<float> out;
    const int n = rate;  // 1 s of 440 Hz in blocks of 1000
    for (int start = 0; start < n; start += 1000) {
      std::vector<float> block;
      for (int i = start; i < std::min(n, start + 1000); ++i) block.push_back(0.5f * std::sin(2 * M_PI * 440.0 * i / rate));
      r.process(block, start + 1000 >= n, out);
    }
    EXPECT_NEAR(static_cast<double>(out.size()), kAnalysisSampleRate, 2.0) << rate;
    // 440 Hz: 880 sign changes per second, away from the filter's edges.
    int crossings = 0;
    for (std::size_t i = 4001; i < 12000; ++i) crossings += (out[i - 1] < 0) != (out[i] < 0);
    EXPECT_NEAR(crossings, 440, 2) << rate;
  }
}

TEST(Analysis, ShortSilenceGivesAValidEmptyAnalysis) {
  const auto path = write_audio("silence-0.1s.wav", 44100, 2, 4410, [](int, int) { return 0.0f; });
  const Analysis a = analyze_audio(path);
  EXPECT_NEAR(a.duration, 0.1, 1e-3);
  EXPECT_TRUE(a.lines.empty());
  EXPECT_TRUE(a.phrases.empty());
  EXPECT_TRUE(a.beats.times.empty());
  EXPECT_EQ(a.beats.tempo_bpm, 0.0);
  EXPECT_EQ(a.frames.frames(), 3u);  // ceil(0.1 s * 30 fps)
  EXPECT_EQ(a.silence_rate, 1.0);
  const auto out = work_dir() / "silence-out";
  write_analysis(a, out, out / "frames.csv");
  EXPECT_TRUE(fs::exists(out / "analysis.json"));
  EXPECT_EQ(fs::file_size(out / "lines.srt"), 0u);
  EXPECT_EQ(read_frame_features(out / "features.t2sf").frames(), 3u);
}

TEST(Analysis, HeaderWithoutSamplesGivesAnEmptyAnalysis) {
  const auto path = write_audio("no-samples.wav", 44100, 1, 0, [](int, int) { return 0.0f; });
  const Analysis a = analyze_audio(path);
  EXPECT_EQ(a.duration, 0.0);
  EXPECT_EQ(a.frames.frames(), 0u);
  EXPECT_TRUE(a.lines.empty());
  EXPECT_EQ(a.silence_rate, 0.0);
}

TEST(AudioDecoder, NonFiniteSamplesAreAnInputErrorNamingTheFirstOnesTime) {
  // 1 s of a tone, then a NaN in the right channel at 1.25 s, an infinity later.
  const auto path = write_audio("nan.wav", 16000, 2, 32000, [](int c, int i) {
    if (c == 1 && i == 20000) return std::numeric_limits<float>::quiet_NaN();
    if (i == 30000) return std::numeric_limits<float>::infinity();
    return 0.25f * std::sin(0.1f * i);
  }, SF_FORMAT_WAV | SF_FORMAT_FLOAT);
  try {
    decode_all(path, 4096);
    FAIL() << "a NaN sample decoded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path.string());
    EXPECT_NE(e.problem().find("sample 20000 of channel 2 (at 1.250 s) is NaN"), std::string::npos) << e.what();
  }
  const auto inf = write_audio("inf.wav", 8000, 1, 800, [](int, int i) {
    return i >= 400 ? -std::numeric_limits<float>::infinity() : 0.0f;
  }, SF_FORMAT_WAV | SF_FORMAT_FLOAT);
  EXPECT_THROW(analyze_audio(inf), InputError);
  try {
    analyze_audio(inf);
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("(at 0.050 s) is infinite"), std::string::npos) << e.what();
  }
}

TEST(Analysis, NoiseGivesNoSungLinesAndNoCrash) {
  std::uint32_t seed = 12345;
  const auto path = write_audio("noise-20s.wav", 44100, 1, 20 * 44100, [&](int, int) {
    seed = seed * 1664525u + 1013904223u;
    return 0.3f * (static_cast<float>(seed >> 8) / 8388608.0f - 1.0f);
  });
  const Analysis a = analyze_audio(path);
  EXPECT_NEAR(a.duration, 20.0, 1e-3);
  EXPECT_EQ(a.frames.frames(), 600u);
  double sung = 0.0;
  for (const auto& p : a.phrases) sung += p.duration();
  EXPECT_LT(sung, 1.0) << "white noise taken for singing";
  EXPECT_TRUE(a.lines.empty());
  EXPECT_TRUE(a.beats.times.empty()) << "white noise has no beat";
}
