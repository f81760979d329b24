#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/lyrics/timed-lyrics.h"
#include "test-support.h"

namespace t2s {
namespace {

TEST(Lrc, MetadataMultipleTimesAndOrdering) {
  auto l = parse_lrc(
      "[ti:Daisy Bell]\n[ar:Harry Dacre]\n[length:00:20.00]\n"
      "[00:05.00]second line\n[00:01.00][00:10.50]chorus line\n[00:03.25]middle\n",
      "d.lrc");
  EXPECT_EQ(l.tags["ti"], "Daisy Bell");
  ASSERT_EQ(l.lines.size(), 4u);
  EXPECT_EQ(l.lines[0].text, "chorus line");
  EXPECT_DOUBLE_EQ(l.lines[0].start, 1.0);
  EXPECT_DOUBLE_EQ(l.lines[0].end, 3.25);
  EXPECT_EQ(l.lines[1].text, "middle");
  EXPECT_EQ(l.lines[3].text, "chorus line");
  EXPECT_DOUBLE_EQ(l.lines[3].start, 10.5);
  EXPECT_DOUBLE_EQ(l.lines[3].end, 20.0);  // from [length:]
}

TEST(Lrc, OffsetShiftsEarlierAndEmptyLineEndsPrevious) {
  auto l = parse_lrc("[offset:+500]\n[00:02.00]one\n[00:04.00]\n[00:06.00]two\n", "o.lrc");
  ASSERT_EQ(l.lines.size(), 2u);
  EXPECT_DOUBLE_EQ(l.lines[0].start, 1.5);
  EXPECT_DOUBLE_EQ(l.lines[0].end, 3.5);  // the empty tag at 4.0 ends it
  EXPECT_DOUBLE_EQ(l.lines[1].start, 5.5);
  EXPECT_LT(l.lines[1].end, 0.0);  // unknown: no length, no word times
}

TEST(Lrc, EnhancedWordTimes) {
  auto l = parse_lrc("[00:12.00]<00:12.00>Daisy <00:12.80>Daisy <00:13.50>give<00:14.25>\r\n", "e.lrc");
  ASSERT_EQ(l.lines.size(), 1u);
  const auto& line = l.lines[0];
  EXPECT_EQ(line.text, "Daisy Daisy give");
  ASSERT_EQ(line.words.size(), 3u);
  EXPECT_EQ(line.words[2].text, "give");
  EXPECT_DOUBLE_EQ(line.words[2].start, 13.5);
  EXPECT_DOUBLE_EQ(line.words[2].end, 14.25);
  EXPECT_DOUBLE_EQ(line.end, 14.25);
}

TEST(Lrc, WriteThenParseRoundTrips) {
  TimedLyrics in;
  in.format = LyricsFormat::kLrc;
  in.tags["ti"] = "t";
  LyricLine a;
  a.start = 1.0;
  a.end = 2.5;
  a.text = "hello world";
  a.words = {{1.0, 1.6, "hello"}, {1.6, 2.5, "world"}};
  LyricLine b;
  b.start = 3.0;
  b.end = 4.0;
  b.text = "again";
  in.lines = {a, b};
  auto out = parse_lrc(write_lrc(in), "rt.lrc");
  ASSERT_EQ(out.lines.size(), 2u);
  EXPECT_EQ(out.lines[0].text, "hello world");
  EXPECT_DOUBLE_EQ(out.lines[0].end, 2.5);
  ASSERT_EQ(out.lines[0].words.size(), 2u);
  EXPECT_DOUBLE_EQ(out.lines[0].words[1].start, 1.6);
  EXPECT_DOUBLE_EQ(out.lines[1].end, 4.0);
  EXPECT_EQ(out.tags["ti"], "t");
}

TEST(Lrc, ErrorsNameTheLine) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      parse_lrc(text, "bad.lrc");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("[00:01.00]ok\n[00:7x.00]bad\n", "bad.lrc:2");
  expect_error("[00:01.00]ok\nno tag here\n", "bad.lrc:2");
  expect_error("[00:01.00]ok\n[00:02.00\n", "bad.lrc:2");
  expect_error("[00:99.00]seconds out of range\n", "bad.lrc:1");
  expect_error("[00:01.00]ok\n[00:05.00]<00:05.00>two <00:04.50>back\n", "bad.lrc:2: word time tag '<00:04.50>'");
  expect_error("[00:05.00]words <00:04.00>first tag before the line\n", "bad.lrc:1: word time tag '<00:04.00>' is earlier "
                                                                         "than its line's time");
}

TEST(Lrc, WordTimesNeverGoBackOnceParsedOrWritten) {
  // a tag 3 ms back is taken as equal; a tag before the line with no words before it is kept
  const auto a = parse_lrc("[00:02.00]<00:01.99>one <00:03.000>two <00:02.997>three\n[00:05.00]\n", "a.lrc");
  ASSERT_EQ(a.lines[0].words.size(), 3u);
  EXPECT_DOUBLE_EQ(a.lines[0].words[0].start, 1.99);
  EXPECT_DOUBLE_EQ(a.lines[0].words[2].start, 3.0);
  // a word starting after its line's end ends where it starts (fuzz finding): what write_lrc writes parses
  const auto b = parse_lrc("[00:01.00]<00:01.00>a <01:04.40>late\n[00:06.00]next\n", "b.lrc");
  EXPECT_DOUBLE_EQ(b.lines[0].words[1].end, 64.4);
  EXPECT_NO_THROW(parse_lrc(write_lrc(b), "written.lrc"));
  EXPECT_NO_THROW(parse_lrc(write_lrc(a), "written.lrc"));
}

TEST(LyricsFile, FormatFromExtensionOrContentAndNonUtf8Error) {
  auto dir = test::scratch_dir("lyrics-load");
  test::write_file(dir / "a.lrc", "\xEF\xBB\xBF[00:01.00]one\r\n[00:02.00]two");
  test::write_file(dir / "b.srt", "1\n00:00:01,000 --> 00:00:02,000\none\n");
  test::write_file(dir / "c.txt", "first line\n\n  second line  \n");
  test::write_file(dir / "d.lyrics", "[00:01.00]sniffed lrc\n");
  test::write_file(dir / "e.lrc", "[00:01.00]caf\xE9\n");
  EXPECT_EQ(load_lyrics(dir / "a.lrc").lines.size(), 2u);
  EXPECT_EQ(load_lyrics(dir / "b.srt").format, LyricsFormat::kSrt);
  auto plain = load_lyrics(dir / "c.txt");
  EXPECT_FALSE(plain.timed());
  ASSERT_EQ(plain.lines.size(), 2u);
  EXPECT_EQ(plain.lines[1].text, "second line");
  EXPECT_EQ(load_lyrics(dir / "d.lyrics").format, LyricsFormat::kLrc);
  try {
    load_lyrics(dir / "e.lrc");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.lrc"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("UTF-8"), std::string::npos);
  }
}

TEST(SrtLyrics, UnorderedAndOverlappingBlocks) {
  auto l = parse_srt_lyrics(
      "2\n00:00:05,000 --> 00:00:07,000\nlater\n\n1\n00:00:01,000 --> 00:00:06,000\nfirst\nsecond half\n", "u.srt");
  ASSERT_EQ(l.lines.size(), 2u);
  EXPECT_EQ(l.lines[0].text, "first second half");
  EXPECT_DOUBLE_EQ(l.lines[0].end, 5.0);  // clipped to the next line's start
  EXPECT_DOUBLE_EQ(l.lines[1].start, 5.0);
  EXPECT_THROW(parse_srt_lyrics("1\n00:00:05,000 --> 00:00:01,000\nreversed\n", "r.srt"), UserError);
}

}  // namespace
}  // namespace t2s
