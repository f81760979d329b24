#pragma once
// A built-in bitmap font for captions and labels drawn into preview frames: printable ASCII
// (0x20-0x7e), 5 x 8 cells (7 rows above the baseline, 1 descender row), drawn at an integer
// scale. Our own glyph table in code; no font files.
//
// Thread-safety: the functions only read the constant table (and write the image they are given).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "think2sing/render/png-writer.h"

namespace t2s {

inline constexpr int kGlyphWidth = 5;    // pixels at scale 1
inline constexpr int kGlyphHeight = 8;   // including the descender row
inline constexpr int kGlyphAdvance = 6;  // one column of spacing
inline constexpr int kCaptionLineHeight = 10;  // a line with one row of spacing above and below

using Rgb8 = std::array<std::uint8_t, 3>;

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

// Darkens the rectangle [x0, x1) x [y0, y1) towards black by `opacity` in [0, 1] (a caption backdrop),
// clipped to the image.
void darken_rect(RgbImage& image, int x0, int y0, int x1, int y1, float opacity);

}  // namespace t2s
