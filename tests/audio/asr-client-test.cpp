// The OpenAI-compatible transcription client, against a local HTTP server that checks the
// upload the way whisper.cpp's server reads it.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <chrono>
#include <thread>

#include "think2sing/audio/analysis.h"
#include "think2sing/audio/asr-client.h"
#include "think2sing/core/error.h"

#if defined(CPPHTTPLIB_OPENSSL_SUPPORT)
#include <httplib.h>
#endif

namespace fs = std::filesystem;
using namespace t2s;

namespace {

const char* kVerboseJson = R"({"task":"transcribe","language":"english","duration":4.0,
  "text":" twinkle twinkle little star how I wonder",
  "segments":[{"id":1,"start":2.5,"end":4.0,"text":" how I wonder "},
              {"id":0,"start":0.46,"end":2.2,"text":" twinkle twinkle little star"},
              {"id":2,"start":4.0,"end":4.0,"text":"  "}]})";

fs::path write_tone(const std::string& name, int rate, int channels, double seconds) {
  const fs::path dir = fs::path(T2S_TEST_WORK) / "asr";
  fs::create_directories(dir);
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
  const fs::path path = dir / name;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  const auto frames = static_cast<int>(seconds * rate);
  std::vector<float> x(static_cast<std::size_t>(frames) * channels);
  for (int i = 0; i < frames; ++i) {
    for (int c = 0; c < channels; ++c) x[static_cast<std::size_t>(i) * channels + c] = 0.3f * std::sin(0.05f * i);
  }
  sf_writef_float(f, x.data(), frames);
  sf_close(f);
  return path;
}

}  // namespace

TEST(AsrClient, ParsesVerboseJsonSegmentsInTimeOrder) {
  const TimedLyrics l = parse_transcription(kVerboseJson, "test");
  EXPECT_EQ(l.format, LyricsFormat::kSrt);
  ASSERT_EQ(l.lines.size(), 2u);  // the blank segment is dropped
  EXPECT_EQ(l.lines[0].text, "twinkle twinkle little star");
  EXPECT_DOUBLE_EQ(l.lines[0].start, 0.46);
  EXPECT_DOUBLE_EQ(l.lines[1].end, 4.0);
  EXPECT_THROW(parse_transcription("{\"text\":\"no segments\"}", "test"), UserError);
  EXPECT_THROW(parse_transcription("<html>", "test"), UserError);
  EXPECT_THROW(parse_transcription(R"({"segments":[{"start":"0","end":1,"text":"x"}]})", "test"), UserError);
}

// whisper.cpp's server (verbose_json "mirrors openai's whisper.transcribe()"): words per segment,
// as tokens — " Dai" + "sy" + "," is one word — with special tokens among them.
const char* kWhisperCppWords = R"({"text":" Daisy, Daisy give me",
  "segments":[{"id":0,"start":0.5,"end":3.0,"text":" Daisy, Daisy give me","words":[
    {"word":"[_BEG_]","start":0.5,"end":0.5,"probability":1.0},
    {"word":" Dai","start":0.52,"end":0.8,"probability":0.9},{"word":"sy","start":0.8,"end":1.1,"probability":0.9},
    {"word":",","start":1.1,"end":1.12,"probability":0.9},{"word":" Daisy","start":1.3,"end":1.9,"probability":0.9},
    {"word":" give","start":2.0,"end":2.4,"probability":0.8},{"word":" me","start":2.45,"end":2.9,"probability":0.8}]}]})";

TEST(AsrClient, WordTimesFromWhisperCppTokensAndFromOpenAisWordList) {
  const TimedLyrics a = parse_transcription(kWhisperCppWords, "test");
  ASSERT_EQ(a.lines.size(), 1u);
  const auto& w = a.lines[0].words;
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0].text, "Daisy,");
  EXPECT_DOUBLE_EQ(w[0].start, 0.52);
  EXPECT_DOUBLE_EQ(w[0].end, 1.12);
  EXPECT_EQ(w[3].text, "me");
  EXPECT_DOUBLE_EQ(w[3].start, 2.45);

  const TimedLyrics b = parse_transcription(R"({"segments":[{"start":0.0,"end":2.0,"text":"one two"},
      {"start":2.0,"end":4.0,"text":"three"}],
    "words":[{"word":"one","start":0.1,"end":0.6},{"word":"two","start":0.7,"end":1.5},{"word":"three","start":2.2,"end":3.0}]})",
                                            "test");
  ASSERT_EQ(b.lines.size(), 2u);
  ASSERT_EQ(b.lines[0].words.size(), 2u);
  EXPECT_EQ(b.lines[0].words[1].text, "two");
  ASSERT_EQ(b.lines[1].words.size(), 1u);
  EXPECT_DOUBLE_EQ(b.lines[1].words[0].start, 2.2);
  EXPECT_THROW(parse_transcription(R"({"segments":[{"start":0,"end":1,"text":"x","words":[{"word":"x"}]}]})", "test"), UserError);
}

TEST(AsrClient, UploadsAnyFormatAs16kMonoWav) {
  const auto flac = write_tone("tone.flac", 44100, 2, 1.0);
  const std::string wav = encode_wav16k(flac);
  ASSERT_GT(wav.size(), 44u);
  EXPECT_EQ(wav.substr(0, 4), "RIFF");
  EXPECT_EQ(wav.substr(8, 8), "WAVEfmt ");
  EXPECT_NEAR(static_cast<double>(wav.size() - 44), 2.0 * 16000, 8.0);
  EXPECT_THROW(encode_wav16k(fs::path(T2S_TEST_WORK) / "asr" / "missing.wav"), InputError);
}

#if defined(CPPHTTPLIB_OPENSSL_SUPPORT)
TEST(AsrClient, PostsMultipartToTheTranscriptionEndpoint) {
  const auto flac = write_tone("song.flac", 48000, 1, 0.5);
  httplib::Server server;
  std::string model, format, auth, filename;
  std::size_t file_bytes = 0;
  server.Post("/v1/audio/transcriptions", [&](const httplib::Request& req, httplib::Response& res) {
    model = req.get_file_value("model").content;
    format = req.get_file_value("response_format").content;
    filename = req.get_file_value("file").filename;
    file_bytes = req.get_file_value("file").content.size();
    auth = req.get_header_value("Authorization");
    res.set_content(kVerboseJson, "application/json");
  });
  server.Post("/broken/v1/audio/transcriptions", [](const httplib::Request&, httplib::Response& res) {
    res.status = 400;
    res.set_content(R"({"error":{"message":"model not loaded"}})", "application/json");
  });
  const int port = server.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  std::thread thread([&] { server.listen_after_bind(); });
  while (!server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));

  AsrConfig config;
  config.url = "http://127.0.0.1:" + std::to_string(port);
  config.model = "large-v3";
  config.api_key = "secret";
  const TimedLyrics l = transcribe_audio(flac, config);
  EXPECT_EQ(l.lines.size(), 2u);
  EXPECT_EQ(model, "large-v3");
  EXPECT_EQ(format, "verbose_json");
  EXPECT_EQ(auth, "Bearer secret");
  EXPECT_EQ(filename, "song.wav");
  EXPECT_NEAR(static_cast<double>(file_bytes), 44 + 16000.0, 8.0);

  config.url += "/v1/";  // a base URL ending in /v1 is used as is
  EXPECT_EQ(transcribe_audio(flac, config).lines.size(), 2u);

  config.url = "http://127.0.0.1:" + std::to_string(port) + "/broken";
  try {
    transcribe_audio(flac, config);
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("HTTP 400: model not loaded"), std::string::npos) << e.what();
  }
  server.stop();
  thread.join();

  config.url = "http://127.0.0.1:" + std::to_string(port);  // nobody listens any more
  EXPECT_THROW(transcribe_audio(flac, config), UserError);
  config.url = "ftp://example.org";
  EXPECT_THROW(transcribe_audio(flac, config), UserError);
}

// The transcription seam end to end (docs/TRANSCRIPTION.md): analyze with --asr-url against a
// server answering as whisper.cpp's does: the lines are the segments, their words the merged
// tokens, and the lyrics' phonemes follow those word times (the word-timed path, as an LRC's).
TEST(AsrClient, WhisperCppWordTimesFeedThePhonemes) {
  const auto flac = write_tone("daisy.flac", 22050, 1, 3.5);
  httplib::Server server;
  server.Post("/v1/audio/transcriptions", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(kWhisperCppWords, "application/json");
  });
  const int port = server.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  std::thread thread([&] { server.listen_after_bind(); });
  while (!server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  AnalysisOptions options;
  options.asr = AsrConfig{};
  options.asr->url = "http://127.0.0.1:" + std::to_string(port);
  options.language = "en";
  const Analysis a = analyze_audio(flac, options);
  server.stop();
  thread.join();
  EXPECT_EQ(a.lyrics_source, "asr");
  ASSERT_FALSE(a.lines.empty());
  ASSERT_EQ(a.lines[0].words.size(), 4u);
  ASSERT_FALSE(a.phonemes.empty());
  // Each word's first phone starts at the word's time from the server.
  const double want[4] = {0.52, 1.3, 2.0, 2.45};
  for (int w = 0; w < 4; ++w) {
    const auto it = std::find_if(a.phonemes.begin(), a.phonemes.end(), [&](const TimedPhone& p) { return p.line == 0 && p.word == w; });
    ASSERT_NE(it, a.phonemes.end()) << "word " << w;
    EXPECT_NEAR(it->start, want[w], 0.02) << "word " << w;
  }
}
#else
TEST(AsrClient, PostsMultipartToTheTranscriptionEndpoint) {
  const auto flac = write_tone("song.flac", 48000, 1, 0.5);
  AsrConfig config;
  config.url = "http://127.0.0.1:9";
  EXPECT_THROW(transcribe_audio(flac, config), NotImplementedError);
  GTEST_SKIP() << "built without cpp-httplib's pkg-config flags: only the 'not built' error is checked";
}
#endif
