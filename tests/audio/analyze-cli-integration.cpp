// `think2sing analyze` end to end: the real binary on a Festival-sung song.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test-songs.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/voice-detector.h"
#include "think2sing/io/wav-file.h"

namespace fs = std::filesystem;
using namespace t2s;
using namespace t2s::test_songs;

namespace {

fs::path work_dir() { return process_work_dir("analyze-cli"); }

// Runs the binary; returns the exit status, stderr in `err`.
int run(const std::string& args, std::string* err = nullptr) {
  const fs::path err_path = work_dir() / "stderr.txt";
  const std::string cmd = std::string(T2S_BINARY) + " " + args + " 2>'" + err_path.string() + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(err_path);
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(AnalyzeCli, WritesAnalysisLinesFeaturesAndFrames) {
  if (!shell("command -v text2wave")) GTEST_SKIP() << "text2wave (festival) is not installed";
  const Score score = twinkle_score();
  const fs::path wav = render_score(score, work_dir());
  ASSERT_FALSE(wav.empty());
  const fs::path lyrics = work_dir() / "twinkle.txt";
  std::ofstream(lyrics) << score_lyrics(score);
  const fs::path out = work_dir() / "out";
  fs::remove_all(out);
  std::string err;
  ASSERT_EQ(run("analyze '" + wav.string() + "' --lyrics '" + lyrics.string() + "' --fps 25 --frames '" +
                    (work_dir() / "frames.csv").string() + "' -o '" + out.string() + "'",
                &err),
            0)
      << err;

  const auto j = nlohmann::json::parse(read(out / "analysis.json"));
  EXPECT_EQ(j["format"], "think2sing-analysis");
  EXPECT_EQ(j["lyrics_source"], "aligned");
  EXPECT_EQ(j["fps"], 25.0);
  EXPECT_EQ(j["source"]["sample_rate"], 16000);
  ASSERT_EQ(j["lines"].size(), score.lines.size());
  const auto truth = score_truth(score);
  for (std::size_t i = 0; i < truth.line_starts.size(); ++i) {
    EXPECT_NEAR(j["lines"][i]["start"].get<double>(), truth.line_starts[i], 0.3);
    EXPECT_EQ(j["lines"][i]["text"], truth.line_text[i]);
    for (const char* level : {"volume", "pitch", "rate"}) {
      const std::string v = j["lines"][i][level];
      EXPECT_TRUE(v == "low" || v == "moderate" || v == "high") << v;
    }
  }
  EXPECT_EQ(j["thresholds"]["source"], "singer");
  EXPECT_GE(j["silence_rate"].get<double>(), 0.0);

  const std::string srt = read(out / "lines.srt");
  EXPECT_NE(srt.find("twinkle twinkle little star  [volume="), std::string::npos) << srt;
  const FrameFeatures f = read_frame_features(out / "features.t2sf");
  EXPECT_EQ(f.fps, 25.0);
  EXPECT_EQ(f.frames(), j["frames"].get<std::size_t>());
  EXPECT_NEAR(static_cast<double>(f.frames()), j["duration_s"].get<double>() * 25.0, 1.0);
  const std::string csv = read(work_dir() / "frames.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), find_voice_detector()
                                               ? "time_s,f0_hz,voicing,loudness_dbfs,onset_strength,voice_probability"
                                               : "time_s,f0_hz,voicing,loudness_dbfs,onset_strength");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), f.frames() + 1);

  // Global thresholds from a file replace the singer's percentiles.
  const fs::path thresholds = work_dir() / "thresholds.json";
  std::ofstream(thresholds) << R"({"volume_dbfs":[-60,-59],"pitch_hz":[1000,2000],"rate_syllables_per_s":[0.1,0.2]})";
  ASSERT_EQ(run("analyze '" + wav.string() + "' --lyrics '" + lyrics.string() + "' --thresholds '" +
                    thresholds.string() + "' -o '" + out.string() + "'",
                &err),
            0)
      << err;
  const auto g = nlohmann::json::parse(read(out / "analysis.json"));
  EXPECT_EQ(g["thresholds"]["source"], "global");
  for (const auto& l : g["lines"]) {
    EXPECT_EQ(l["volume"], "high");
    EXPECT_EQ(l["pitch"], "low");
    EXPECT_EQ(l["rate"], "high");
  }
}

TEST(AnalyzeCli, BadAudioIsAUserErrorNamingTheFile) {
  const fs::path empty = work_dir() / "empty.wav";
  std::ofstream(empty).close();
  std::string err;
  EXPECT_EQ(run("analyze '" + empty.string() + "' -o '" + (work_dir() / "never").string() + "'", &err), 2);
  EXPECT_NE(err.find("error: cannot read '" + empty.string() + "': file is empty"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(work_dir() / "never" / "analysis.json"));

  const fs::path text = work_dir() / "notes.wav";
  std::ofstream(text) << "RIFF but not really\n";
  EXPECT_EQ(run("analyze '" + text.string() + "' -o '" + (work_dir() / "never").string() + "'", &err), 2);
  EXPECT_NE(err.find("error: cannot read '" + text.string() + "'"), std::string::npos) << err;
}

// Issue 38: with the shipped voice detector, a band alone yields no line. The first 10.5 s of
// fishin_en_band (real, CC BY 3.0) are its instrumental intro (the voice enters at 11.1 s); the
// detector never heard this recording in training (data/voice-detector/SOURCES.md).
TEST(AnalyzeCli, AnInstrumentalGetsNoLinesAndAWarning) {
  if (!find_voice_detector()) GTEST_SKIP() << "no voice detector installed";
  const fs::path song = fs::path(T2S_TEST_DATA) / "real" / "fishin_en_band.flac";
  MonoAudio intro = read_mono_audio(song);
  intro.samples.resize(static_cast<std::size_t>(10.5 * intro.sample_rate));
  const fs::path wav = work_dir() / "fishin-intro.wav";
  write_wav(wav, intro.samples, intro.sample_rate);
  for (const bool lyrics : {false, true}) {
    const fs::path out = work_dir() / (lyrics ? "intro-lyrics" : "intro");
    const fs::path text = work_dir() / "intro.txt";
    std::ofstream(text) << "let's go fishin' down by the river\nwe'll catch a big one\n";
    std::string err;
    ASSERT_EQ(run("analyze '" + wav.string() + "' -o '" + out.string() + "'" +
                      (lyrics ? " --lyrics '" + text.string() + "'" : std::string()),
                  &err),
              0)
        << err;
    const auto j = nlohmann::json::parse(read(out / "analysis.json"));
    EXPECT_TRUE(j["lines"].empty()) << j["lines"].dump();
    EXPECT_TRUE(j["phrases"].empty()) << j["phrases"].dump();
    EXPECT_FALSE(j["voice_detector"].is_null());
    EXPECT_NE(err.find("no singing voice found"), std::string::npos) << err;
    if (lyrics) {
      EXPECT_NE(err.find("timed lyrics (LRC)"), std::string::npos) << err;
    }
  }
}

// Issue 38 item 3: without lyrics, no untexted unit starts in fishin's instrumental intro or break.
TEST(AnalyzeCli, UntextedUnitsStayOutOfTheBandsIntroAndBreaks) {
  if (!find_voice_detector()) GTEST_SKIP() << "no voice detector installed";
  const fs::path real = fs::path(T2S_TEST_DATA) / "real";
  const fs::path out = work_dir() / "fishin";
  std::string err;
  ASSERT_EQ(run("analyze '" + (real / "fishin_en_band.flac").string() + "' --frames '" + (out / "f.csv").string() +
                    "' -o '" + out.string() + "'",
                &err),
            0)
      << err;
  const auto truth = nlohmann::json::parse(read(real / "fishin_en_band.json"));
  const auto j = nlohmann::json::parse(read(out / "analysis.json"));
  ASSERT_FALSE(j["lines"].empty());
  for (const auto& l : j["lines"]) {
    const double s = l["start"].get<double>();
    for (const auto& x : truth["instrumental"])
      EXPECT_FALSE(s >= x[0].get<double>() && s < x[1].get<double>() - 0.2)
          << "an untexted unit starts at " << s << " s, inside the instrumental " << x[0] << "-" << x[1];
  }
  // The features carry the detector's probability (features.t2sf version 2, the CSV's sixth column).
  const FrameFeatures f = read_frame_features(out / "features.t2sf");
  ASSERT_EQ(f.voice_probability.size(), f.frames());
  EXPECT_NE(read(out / "f.csv").find(",voice_probability\n"), std::string::npos);
}
