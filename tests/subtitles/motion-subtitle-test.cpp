#include <gtest/gtest.h>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/subtitles/motion-subtitle.h"
#include "test-support.h"

namespace t2s {
namespace {

std::vector<MotionSubtitle> sample() {
  return {
      {2.0, 3.5, Region::kEyebrows, "raise slightly", 0},
      {0.5, 1.5, Region::kMouth, "smile with parted lips gently", 0},
      {0.5, 4.0, Region::kNeck, "The head sways to the rhythm", 0},
      {5.0, 6.0, Region::kEyes, "The eyes close.", 0},
  };
}

TEST(MotionSubtitles, WriteParseRoundTripSortedByTime) {
  auto text = write_motion_subtitles(sample());
  auto back = parse_motion_subtitles(text, "rt.srt");
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[0].region, Region::kMouth);  // 0.5 s, mouth before neck
  EXPECT_EQ(back[1].region, Region::kNeck);
  EXPECT_EQ(back[2].description, "raise slightly");
  EXPECT_DOUBLE_EQ(back[3].start, 5.0);
  EXPECT_NE(text.find("1\n00:00:00,500 --> 00:00:01,500\nmouth: smile with parted lips gently\n\n"), std::string::npos) << text;
}

TEST(MotionSubtitles, PaperOneLineFormAndMixedBlocks) {
  auto subs = parse_motion_subtitles(
      "00:00:01,000 --> 00:00:02,500: mouth smile gently\n"
      "00:00:03,000 --> 00:00:04,000: eyebrows: furrow strongly\n"
      "\n"
      "3\n00:00:05,000 --> 00:00:06,000\neyes: The eyes widen.\nneck: The head tilts left\n",
      "mixed.srt");
  ASSERT_EQ(subs.size(), 4u);
  EXPECT_EQ(subs[0].description, "smile gently");
  EXPECT_EQ(subs[1].region, Region::kEyebrows);
  EXPECT_EQ(subs[1].description, "furrow strongly");
  EXPECT_EQ(subs[3].region, Region::kNeck);
  EXPECT_DOUBLE_EQ(subs[3].start, 5.0);
}

TEST(MotionSubtitles, ErrorsNameLineNumbers) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      parse_motion_subtitles(text, "e.srt");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what() << " / expected: " << needle;
    }
  };
  expect_error("1\n00:00:01,000 --> 00:00:02,000\nnose: wrinkle\n", "e.srt:3: unknown region 'nose'");
  expect_error("1\n00:00:01,000 --> 00:00:02,000\nmouth:\n", "e.srt:3: missing motion description");
  expect_error("00:00:05,000 --> 00:00:02,000: mouth smile\n", "e.srt:1: end time is before start time");
  expect_error("1\n00:00:01,000 --> 00:00:02,000\nmouth: ok\n\n2\n00:00:02,000 -> 00:00:03,000\n", "e.srt:6");
}

TEST(MotionSubtitles, FfmpegReadsOurFiles) {
  auto dir = test::scratch_dir("subs-ffmpeg");
  write_file_atomic(dir / "subs.srt", write_motion_subtitles(sample()));
  // ffmpeg's null muxer takes no subtitle stream unless one is encoded: decode to ASS and discard.
  auto r = test::run_command("ffmpeg -nostdin -v error -i " + (dir / "subs.srt").string() + " -map 0 -c:s ass -f null -");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "") << "ffmpeg reported: " << r.output;
  // And ffmpeg's own re-serialisation holds the same events.
  r = test::run_command("ffmpeg -nostdin -v error -i " + (dir / "subs.srt").string() + " -f srt -");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto again = parse_motion_subtitles(r.output, "ffmpeg-output");
  auto original = parse_motion_subtitles(test::read_file(dir / "subs.srt"), "subs.srt");
  ASSERT_EQ(again.size(), original.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].region, original[i].region);
    EXPECT_EQ(again[i].description, original[i].description);
    EXPECT_NEAR(again[i].start, original[i].start, 0.011);
    EXPECT_NEAR(again[i].end, original[i].end, 0.011);
  }
  // The paper's one-line form is accepted on input (we always write standard blocks).
  write_file_atomic(dir / "oneline.srt", "00:00:01,000 --> 00:00:02,500: mouth smile gently\n");
  EXPECT_EQ(parse_motion_subtitles(test::read_file(dir / "oneline.srt"), "oneline.srt").size(), 1u);
}

}  // namespace
}  // namespace t2s
