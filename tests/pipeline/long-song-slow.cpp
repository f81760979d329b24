// A 10-minute song through `think2sing animate --no-video`: windowed generation with inpainted,
// cross-faded overlaps must leave no seam, and a long song must work at all (bounded memory).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test-support.h"
#include "think2sing/io/wav-file.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

TEST(AnimateLong, TenMinuteSongHasNoSeam) {
  const fs::path d = test::scratch_dir("animate-ten-minutes");
  // the bundled song sung over and over: 10 minutes
  const MonoAudio daisy = read_mono_audio(fs::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.flac");
  std::vector<float> song;
  const std::size_t total = static_cast<std::size_t>(600.0 * daisy.sample_rate);
  while (song.size() < total) song.insert(song.end(), daisy.samples.begin(), daisy.samples.end());
  song.resize(total);
  write_wav(d / "ten-minutes.wav", song, daisy.sample_rate);

  auto r = test::run_think2sing("animate '" + (d / "ten-minutes.wav").string() + "' --no-video -o '" + (d / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto run = nlohmann::json::parse(test::read_file(d / "out" / "run.json"));
  const auto& g = run.at("generate");
  EXPECT_EQ(g.at("frames").get<int>(), 18000);
  EXPECT_GT(g.at("windows").get<int>(), 150);
  const auto& seam = g.at("seam");
  const double max_join = seam.at("max_join_velocity").get<double>();
  const double p99 = seam.at("p99_inside_velocity").get<double>();
  RecordProperty("max_join_velocity", std::to_string(max_join));
  RecordProperty("p99_inside_velocity", std::to_string(p99));
  RecordProperty("generate_s", std::to_string(run.at("timings_s").at("generate").get<double>()));
  EXPECT_GT(seam.at("joins").get<int>(), 300);
  EXPECT_LE(max_join, p99) << "the largest frame-to-frame velocity at a window join exceeds the 99th percentile inside windows";
}

}  // namespace
}  // namespace t2s
