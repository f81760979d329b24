// The built-in caption font: every printable ASCII character has a glyph, nothing else has one;
// the TrueType caption font (DejaVu Sans): text in any language the face covers (issue 21.9).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "think2sing/io/text-file.h"
#include "think2sing/render/caption-font.h"

namespace t2s {
namespace {

int ink(const RgbImage& img) {
  int n = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 3) n += img.pixels[i] != 0 ? 1 : 0;
  return n;
}

TEST(CaptionFont, PrintableAsciiHasDistinctNonEmptyGlyphs) {
  std::set<std::array<std::uint8_t, kGlyphHeight>> seen;
  for (int c = 0x21; c <= 0x7e; ++c) {
    const auto* g = caption_glyph(static_cast<char>(c));
    ASSERT_NE(g, nullptr) << c;
    int bits = 0;
    for (auto row : *g) {
      EXPECT_EQ(row & ~0x1f, 0) << "glyph wider than 5 columns: " << static_cast<char>(c);
      bits += __builtin_popcount(row);
    }
    EXPECT_GE(bits, 2) << static_cast<char>(c);
    EXPECT_TRUE(seen.insert(*g).second) << "two characters share the glyph of " << static_cast<char>(c);
    // Drawn at scale 2, a glyph covers its 10 x 16 cell only, with 4 pixels per bit.
    RgbImage img(20, 24);
    const char s[2] = {static_cast<char>(c), 0};
    EXPECT_EQ(draw_caption_text(img, 2, 3, s, 2, {255, 255, 255}), 2 + kGlyphAdvance * 2);
    EXPECT_EQ(ink(img), 4 * bits) << static_cast<char>(c);
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        if (img.at(x, y)[0]) {
          EXPECT_TRUE(x >= 2 && x < 12 && y >= 3 && y < 19) << static_cast<char>(c) << " at " << x << "," << y;
        }
      }
    }
  }
  const auto* space = caption_glyph(' ');
  ASSERT_NE(space, nullptr);
  for (auto row : *space) EXPECT_EQ(row, 0);
}

TEST(CaptionFont, NothingOutsidePrintableAscii) {
  for (int c = 0; c < 256; ++c) {
    if (c >= 0x20 && c <= 0x7e) continue;
    EXPECT_EQ(caption_glyph(static_cast<char>(c)), nullptr) << c;
    RgbImage img(16, 16);
    const char s[2] = {static_cast<char>(c), 0};
    draw_caption_text(img, 0, 0, std::string_view(s, 1), 1, {255, 255, 255});
    if (c < 0xc0) {
      EXPECT_EQ(ink(img), 0) << c;  // control and continuation bytes draw nothing
    }
  }
}

TEST(CaptionFont, NonAsciiCodePointsBecomeOneQuestionMark) {
  EXPECT_EQ(caption_printable("na\xc3\xafve\tok\n"), "na?ve ok");
  EXPECT_EQ(caption_printable("\xe2\x86\x92 x"), "? x");
  EXPECT_EQ(caption_text_width("", 2), 0);
  EXPECT_EQ(caption_text_width("ab", 1), 11);
  EXPECT_EQ(caption_text_width("ab", 3), 33);
}

TEST(CaptionFont, FitShortensWithAnEllipsis) {
  EXPECT_EQ(fit_caption_text("short", 100, 1), "short");
  const std::string fitted = fit_caption_text("raise the inner brows slowly", 60, 1);
  EXPECT_LE(caption_text_width(fitted, 1), 60);
  EXPECT_EQ(fitted, "raise...");
  EXPECT_EQ(fit_caption_text("anything", 5, 1), "");
}

TEST(CaptionFont, DarkenRectIsClippedAndProportional) {
  RgbImage img(4, 4);
  std::fill(img.pixels.begin(), img.pixels.end(), std::uint8_t{200});
  darken_rect(img, -2, 1, 2, 10, 0.5f);
  EXPECT_EQ(img.at(0, 0)[0], 200);
  EXPECT_EQ(img.at(1, 3)[1], 100);
  EXPECT_EQ(img.at(2, 2)[2], 200);
}

// Setup installs fonts-dejavu-core: the standard caption font is TrueType there.
TEST(CaptionFont, TheStandardFontDrawsAccentsAndSymbolsAsWritten) {
  const CaptionFont font = CaptionFont::standard(2);
  ASSERT_TRUE(font.truetype()) << "no caption face: install fonts-dejavu-core";
  // What the bitmap font turned into '?' is kept; what DejaVu lacks (CJK) is '?', controls dropped.
  EXPECT_EQ(font.printable("na\xc3\xafve \xe2\x86\x92 \xc3\xa9l\xc3\xa8ve\tok\n"), "na\xc3\xafve \xe2\x86\x92 \xc3\xa9l\xc3\xa8ve ok");
  EXPECT_EQ(font.printable("\xe6\xad\x8c x"), "? x");
  EXPECT_EQ(CaptionFont::bitmap(2).printable("na\xc3\xafve"), "na?ve");
  // An accented letter is drawn with its accent: more ink above the x-height than the plain letter.
  auto ink_above = [&](const std::string& text) {
    RgbImage img(60, 30);
    font.draw(img, 2, 2, text, {255, 255, 255});
    int n = 0;
    for (int y = 0; y < 2 + 2 * 3; ++y)
      for (int x = 0; x < img.width; ++x) n += img.at(x, y)[0] > 64;
    return n;
  };
  EXPECT_GT(ink_above("\xc3\xa9"), ink_above("e") + 3);
  // Two different non-ASCII letters draw different pixels (not one '?' for both).
  auto drawn = [&](const std::string& text) {
    RgbImage img(40, 30);
    font.draw(img, 2, 2, text, {255, 255, 255});
    return img.pixels;
  };
  EXPECT_NE(drawn("\xc3\xb1"), drawn("\xc3\xbc"));  // n-tilde, u-umlaut
  EXPECT_NE(drawn("\xce\xb1"), drawn("?"));            // Greek alpha
  // The glyphs stay inside the caption line: text top at y, line of kCaptionLineHeight * scale.
  RgbImage img(200, 40);
  const int y = 10, end = font.draw(img, 0, y, "\xc3\x89g\xc3\xa7yp \xe2\x86\x92", {255, 255, 255});
  EXPECT_EQ(end, font.width("\xc3\x89g\xc3\xa7yp \xe2\x86\x92"));
  for (int py = 0; py < img.height; ++py)
    for (int px = 0; px < img.width; ++px)
      if (img.at(px, py)[0] > 64) {
        EXPECT_TRUE(py >= y - 2 && py < y - 2 + kCaptionLineHeight * 2) << px << "," << py;
      }
}

TEST(CaptionFont, TheStandardFontFitsAtACodePoint) {
  const CaptionFont font = CaptionFont::standard(1);
  ASSERT_TRUE(font.truetype());
  const std::string text = "\xc3\xa9l\xc3\xa8ve \xc3\xa9l\xc3\xa8ve \xc3\xa9l\xc3\xa8ve \xc3\xa9l\xc3\xa8ve";
  EXPECT_EQ(font.fit(text, 1000), text);
  for (int w = 10; w < font.width(text); w += 3) {
    const std::string fitted = font.fit(text, w);
    EXPECT_LE(font.width(fitted), w);
    for (char32_t c : decode_utf8(fitted)) EXPECT_NE(c, 0xfffd) << "cut inside a code point at width " << w;
  }
}

}  // namespace
}  // namespace t2s
