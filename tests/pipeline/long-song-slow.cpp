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
  const int joins = seam.at("joins").get<int>();
  EXPECT_GT(joins, 300);
  for (const char* k : {"mean_join_velocity", "mean_inside_velocity", "joins_above_p99_inside", "max_join_velocity",
                        "p99_inside_velocity"})
    RecordProperty(k, seam.at(k).dump());
  RecordProperty("generate_s", std::to_string(run.at("timings_s").at("generate").get<double>()));
  // Joins no rougher than the rest (eval/seam.h): mean velocity within 10 % of the inside mean and
  // at most 1 + 2 % of joins above the inside 99th percentile (hard inpainting: 1.40x and 10 of 398).
  EXPECT_LE(seam.at("mean_join_velocity").get<double>(), 1.1 * seam.at("mean_inside_velocity").get<double>()) << seam.dump();
  EXPECT_LE(seam.at("joins_above_p99_inside").get<int>(), 1 + 0.02 * joins) << seam.dump();
  EXPECT_TRUE(seam.at("seamless").get<bool>()) << seam.dump();
}

}  // namespace
}  // namespace t2s
