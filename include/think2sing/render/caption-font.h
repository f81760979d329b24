#pragma once
// Captions and labels drawn into preview frames. CaptionFont draws any UTF-8 text in the standard
// TrueType face (caption-typeface.h, DejaVu Sans) and falls back to the built-in bitmap font below
// when no face can be read. The bitmap font: printable ASCII (0x20-0x7e), 5 x 8 cells (7 rows above
// the baseline, 1 descender row), drawn at an integer scale; our own glyph table in code.
//
// Thread-safety: the functions only read the constant table (and write the image they are given).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "think2sing/render/caption-typeface.h"
#include "think2sing/render/png-writer.h"

namespace t2s {

inline constexpr int kGlyphWidth = 5;    // pixels at scale 1
inline constexpr int kGlyphHeight = 8;   // including the descender row
inline constexpr int kGlyphAdvance = 6;  // one column of spacing
inline constexpr int kCaptionLineHeight = 10;  // a line with one row of spacing above and below

// Glyph rows, top first: bit 4 is the leftmost column. nullptr for a byte outside printable ASCII.
const std::array<std::uint8_t, kGlyphHeight>* caption_glyph(char c);

// What draw_caption_text draws: printable ASCII as is, tab as a space, each other UTF-8 code point
// as '?', other control bytes dropped.
std::string caption_printable(std::string_view utf8);

// Width in pixels of `text` (after caption_printable) at `scale`: advance * characters, less the
// trailing spacing column.
int caption_text_width(std::string_view text, int scale);

// `text` shortened with "..." so that it fits in `max_width` pixels at `scale` (unchanged if it fits).
std::string fit_caption_text(std::string_view text, int max_width, int scale);

// Draws `text` with its top-left corner at (x, y), clipped to the image. Returns the x after the text.
int draw_caption_text(RgbImage& image, int x, int y, std::string_view text, int scale, Rgb8 color);

// Caption text at an integer `scale` with the bitmap font's line geometry (a line is
// kCaptionLineHeight * scale pixels; the text's top is `scale` below it, its baseline 7 * scale
// below that), in the standard TrueType face or, without one, the bitmap font.
class CaptionFont {
 public:
  static CaptionFont standard(int scale);  // the TrueType face when CaptionTypeface::standard() has one
  static CaptionFont bitmap(int scale);
  bool truetype() const { return face_ != nullptr; }
  // What draw() draws of `utf8`: tab as a space, other control characters dropped, characters the
  // face lacks (every non-ASCII one for the bitmap font) as '?'.
  std::string printable(std::string_view utf8) const;
  int width(std::string_view utf8) const;
  // `utf8` shortened at a code point (at a word when one is near) with "..." to fit `max_width`.
  std::string fit(std::string_view utf8, int max_width) const;
  // Draws with the text's top-left at (x, y); returns the x after it.
  int draw(RgbImage& image, int x, int y, std::string_view utf8, Rgb8 color) const;

 private:
  CaptionFont(const CaptionTypeface* face, int scale) : face_(face), scale_(scale < 1 ? 1 : scale) {}
  std::u32string shown(std::string_view utf8) const;  // printable()'s code points (TrueType only)
  int em() const { return 9 * scale_; }  // DejaVu's cap height at 9 px is about the bitmap's 7 rows
  const CaptionTypeface* face_;
  int scale_;
};

// Darkens the rectangle [x0, x1) x [y0, y1) towards black by `opacity` in [0, 1] (a caption backdrop),
// clipped to the image.
void darken_rect(RgbImage& image, int x0, int y0, int x1, int y1, float opacity);

}  // namespace t2s
