#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/io/srt.h"
#include "think2sing/io/text-file.h"
#include "test-support.h"

namespace t2s {
namespace {

TEST(TextFile, StripsBomAndValidatesUtf8) {
  auto dir = test::scratch_dir("text-file");
  test::write_file(dir / "bom.txt", "\xEF\xBB\xBFhello\n");
  EXPECT_EQ(read_text_file(dir / "bom.txt"), "hello\n");
  test::write_file(dir / "latin1.txt", "ok line\ncaf\xE9 au lait\n");
  try {
    read_text_file(dir / "latin1.txt");
    FAIL();
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("latin1.txt"), std::string::npos) << m;
    EXPECT_NE(m.find("line 2"), std::string::npos) << m;
    EXPECT_NE(m.find("UTF-8"), std::string::npos) << m;
  }
  EXPECT_THROW(read_text_file(dir / "nope.txt"), InputError);
  test::write_file(dir / "big.txt", std::string(2000, 'a'));
  EXPECT_THROW(read_text_file(dir / "big.txt", 1000), InputError);
}

TEST(TextFile, Utf8Validator) {
  EXPECT_FALSE(find_invalid_utf8("plain ascii"));
  EXPECT_FALSE(find_invalid_utf8("\xC3\xA9\xE2\x82\xAC\xF0\x9F\x8E\xB5"));  // é € 🎵
  EXPECT_EQ(find_invalid_utf8("ab\xC0\xAF"), 2u);                           // overlong
  EXPECT_EQ(find_invalid_utf8("\xED\xA0\x80"), 0u);                         // surrogate
  EXPECT_EQ(find_invalid_utf8("x\xE2\x82"), 1u);                            // truncated
}

TEST(TextFile, Utf8ExcerptCutsAtCodePointsAndReplacesBadBytes) {
  const std::string e_acute = "\xc3\xa9";
  EXPECT_EQ(utf8_excerpt("abc", 10), "abc");
  EXPECT_EQ(utf8_excerpt("abc" + e_acute, 4), "abc");  // never half a character
  EXPECT_EQ(utf8_excerpt("abc" + e_acute, 5), "abc" + e_acute);
  EXPECT_EQ(utf8_excerpt("a\xff\xfe" + e_acute + "b", 100), "a??" + e_acute + "b");
  EXPECT_EQ(utf8_excerpt(std::string("\0x\xc3", 3), 100), std::string("\0x?", 3));
  const std::string cut = utf8_excerpt(std::string(119, 'a') + e_acute + e_acute, 120);
  EXPECT_EQ(cut, std::string(119, 'a'));
  EXPECT_FALSE(find_invalid_utf8(utf8_excerpt("\xf0\x9f\x98\x80\xf0\x9f", 7)).has_value());
}

TEST(TextFile, DecodesUtf8WithEachBadByteAReplacementAndEncodesItBack) {
  EXPECT_EQ(decode_utf8("a\xc3\xaf\xe2\x86\x92\xf0\x9f\x8e\xb5"), (std::u32string{U'a', 0xef, 0x2192, 0x1f3b5}));
  EXPECT_EQ(decode_utf8("\xff" "b"), (std::u32string{0xfffd, U'b'}));
  EXPECT_EQ(decode_utf8("\xc3"), std::u32string{0xfffd});            // cut short
  EXPECT_EQ(decode_utf8("\xc0\xaf"), (std::u32string{0xfffd, 0xfffd}));  // overlong '/'
  EXPECT_EQ(decode_utf8("\xed\xa0\x80"), (std::u32string{0xfffd, 0xfffd, 0xfffd}));  // a surrogate
  const std::string text = "na\xc3\xafve \xe2\x86\x92 \xf0\x9f\x8e\xb5";
  EXPECT_EQ(encode_utf8(decode_utf8(text)), text);
}

TEST(TextFile, SplitLinesHandlesAllEndings) {
  auto lines = split_lines("a\r\nb\nc\rd");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "a");
  EXPECT_EQ(lines[3], "d");
  EXPECT_EQ(split_lines("a\n\nb\n").size(), 3u);
}

TEST(Srt, TimesParseAndFormat) {
  double t;
  ASSERT_TRUE(parse_srt_time("01:02:03,456", &t));
  EXPECT_DOUBLE_EQ(t, 3723.456);
  ASSERT_TRUE(parse_srt_time("00:00:01.5", &t));
  EXPECT_DOUBLE_EQ(t, 1.5);
  EXPECT_FALSE(parse_srt_time("00:61:00,000", &t));
  EXPECT_FALSE(parse_srt_time("garbage", &t));
  EXPECT_FALSE(parse_srt_time("00:00:01,0000", &t));
  EXPECT_EQ(format_srt_time(3723.456), "01:02:03,456");
  EXPECT_EQ(format_srt_time(0.0005), "00:00:00,001");
}

TEST(Srt, ParsesCrlfMissingIndexAndFinalNewline) {
  auto blocks = parse_srt("1\r\n00:00:01,000 --> 00:00:02,000\r\nhello\r\nworld\r\n\r\n00:00:03,000 --> 00:00:04,500\r\nbye", "s.srt");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].lines, (std::vector<std::string>{"hello", "world"}));
  EXPECT_DOUBLE_EQ(blocks[1].end, 4.5);
  EXPECT_EQ(blocks[1].line_number, 6);
  try {
    parse_srt("1\n00:00:01,000 --> 00:00:02,000\nhi\n\n2\n00:00:0x,000 --> 00:00:03,000\nyo\n", "bad.srt");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.srt:6"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace t2s
