#include "think2sing/render/caption-font.h"

#include <algorithm>
#include <stdexcept>

#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

// One glyph per line, ' ' to '~': eight rows of five columns ('#' = ink), top row first; the
// last row is the descender.
constexpr const char* kGlyphRows[] = {
    "..... ..... ..... ..... ..... ..... ..... .....",  // ' '
    "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.. .....",  // !
    ".#.#. .#.#. .#.#. ..... ..... ..... ..... .....",  // "
    ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#. .....",  // #
    "..#.. .#### #.#.. .###. ..#.# ####. ..#.. .....",  // $
    "##... ##..# ...#. ..#.. .#... #..## ...## .....",  // %
    ".##.. #..#. #.#.. .#... #.#.# #..#. .##.# .....",  // &
    "..#.. ..#.. .#... ..... ..... ..... ..... .....",  // '
    "...#. ..#.. .#... .#... .#... ..#.. ...#. .....",  // (
    ".#... ..#.. ...#. ...#. ...#. ..#.. .#... .....",  // )
    "..... ..#.. #.#.# .###. #.#.# ..#.. ..... .....",  // *
    "..... ..#.. ..#.. ##### ..#.. ..#.. ..... .....",  // +
    "..... ..... ..... ..... ..... .##.. ..#.. .#...",  // ,
    "..... ..... ..... ##### ..... ..... ..... .....",  // -
    "..... ..... ..... ..... ..... .##.. .##.. .....",  // .
    "..... ....# ...#. ..#.. .#... #.... ..... .....",  // /
    ".###. #...# #..## #.#.# ##..# #...# .###. .....",  // 0
    "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // 1
    ".###. #...# ....# ...#. ..#.. .#... ##### .....",  // 2
    "##### ...#. ..#.. ...#. ....# #...# .###. .....",  // 3
    "...#. ..##. .#.#. #..#. ##### ...#. ...#. .....",  // 4
    "##### #.... ####. ....# ....# #...# .###. .....",  // 5
    "..##. .#... #.... ####. #...# #...# .###. .....",  // 6
    "##### ....# ...#. ..#.. .#... .#... .#... .....",  // 7
    ".###. #...# #...# .###. #...# #...# .###. .....",  // 8
    ".###. #...# #...# .#### ....# ...#. .##.. .....",  // 9
    "..... .##.. .##.. ..... .##.. .##.. ..... .....",  // :
    "..... .##.. .##.. ..... .##.. ..#.. .#... .....",  // ;
    "...#. ..#.. .#... #.... .#... ..#.. ...#. .....",  // <
    "..... ..... ##### ..... ##### ..... ..... .....",  // =
    ".#... ..#.. ...#. ....# ...#. ..#.. .#... .....",  // >
    ".###. #...# ....# ...#. ..#.. ..... ..#.. .....",  // ?
    ".###. #...# ....# .##.# #.#.# #.#.# .###. .....",  // @
    ".###. #...# #...# ##### #...# #...# #...# .....",  // A
    "####. #...# #...# ####. #...# #...# ####. .....",  // B
    ".###. #...# #.... #.... #.... #...# .###. .....",  // C
    "###.. #..#. #...# #...# #...# #..#. ###.. .....",  // D
    "##### #.... #.... ####. #.... #.... ##### .....",  // E
    "##### #.... #.... ####. #.... #.... #.... .....",  // F
    ".###. #...# #.... #.### #...# #...# .#### .....",  // G
    "#...# #...# #...# ##### #...# #...# #...# .....",  // H
    ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // I
    "..### ...#. ...#. ...#. ...#. #..#. .##.. .....",  // J
    "#...# #..#. #.#.. ##... #.#.. #..#. #...# .....",  // K
    "#.... #.... #.... #.... #.... #.... ##### .....",  // L
    "#...# ##.## #.#.# #.#.# #...# #...# #...# .....",  // M
    "#...# #...# ##..# #.#.# #..## #...# #...# .....",  // N
    ".###. #...# #...# #...# #...# #...# .###. .....",  // O
    "####. #...# #...# ####. #.... #.... #.... .....",  // P
    ".###. #...# #...# #...# #.#.# #..#. .##.# .....",  // Q
    "####. #...# #...# ####. #.#.. #..#. #...# .....",  // R
    ".#### #.... #.... .###. ....# ....# ####. .....",  // S
    "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",  // T
    "#...# #...# #...# #...# #...# #...# .###. .....",  // U
    "#...# #...# #...# #...# #...# .#.#. ..#.. .....",  // V
    "#...# #...# #...# #.#.# #.#.# #.#.# .#.#. .....",  // W
    "#...# #...# .#.#. ..#.. .#.#. #...# #...# .....",  // X
    "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.. .....",  // Y
    "##### ....# ...#. ..#.. .#... #.... ##### .....",  // Z
    ".###. .#... .#... .#... .#... .#... .###. .....",  // [
    "..... #.... .#... ..#.. ...#. ....# ..... .....",  // backslash
    ".###. ...#. ...#. ...#. ...#. ...#. .###. .....",  // ]
    "..#.. .#.#. #...# ..... ..... ..... ..... .....",  // ^
    "..... ..... ..... ..... ..... ..... ##### .....",  // _
    ".#... ..#.. ...#. ..... ..... ..... ..... .....",  // `
    "..... ..... .###. ....# .#### #...# .#### .....",  // a
    "#.... #.... #.##. ##..# #...# #...# ####. .....",  // b
    "..... ..... .###. #.... #.... #...# .###. .....",  // c
    "....# ....# .##.# #..## #...# #...# .#### .....",  // d
    "..... ..... .###. #...# ##### #.... .###. .....",  // e
    "..##. .#..# .#... ###.. .#... .#... .#... .....",  // f
    "..... ..... .#### #...# #...# .#### ....# .###.",  // g
    "#.... #.... #.##. ##..# #...# #...# #...# .....",  // h
    "..#.. ..... .##.. ..#.. ..#.. ..#.. .###. .....",  // i
    "...#. ..... ..##. ...#. ...#. ...#. #..#. .##..",  // j
    "#.... #.... #..#. #.#.. ##... #.#.. #..#. .....",  // k
    ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",  // l
    "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.# .....",  // m
    "..... ..... #.##. ##..# #...# #...# #...# .....",  // n
    "..... ..... .###. #...# #...# #...# .###. .....",  // o
    "..... ..... ####. #...# #...# ####. #.... #....",  // p
    "..... ..... .#### #...# #...# .#### ....# ....#",  // q
    "..... ..... #.##. ##..# #.... #.... #.... .....",  // r
    "..... ..... .#### #.... .###. ....# ####. .....",  // s
    ".#... .#... ###.. .#... .#... .#..# ..##. .....",  // t
    "..... ..... #...# #...# #...# #..## .##.# .....",  // u
    "..... ..... #...# #...# #...# .#.#. ..#.. .....",  // v
    "..... ..... #...# #...# #.#.# #.#.# .#.#. .....",  // w
    "..... ..... #...# .#.#. ..#.. .#.#. #...# .....",  // x
    "..... ..... #...# #...# #...# .#### ....# .###.",  // y
    "..... ..... ##### ...#. ..#.. .#... ##### .....",  // z
    "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#. .....",  // {
    "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",  // |
    ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#... .....",  // }
    "..... ..... .#... #.#.# ...#. ..... ..... .....",  // ~
};
constexpr int kFirst = 0x20, kCount = 0x7f - 0x20;
static_assert(sizeof(kGlyphRows) / sizeof(kGlyphRows[0]) == kCount, "one glyph per printable ASCII character");

using GlyphTable = std::array<std::array<std::uint8_t, kGlyphHeight>, kCount>;

// Parsed at compile time; a malformed row is a compile error.
constexpr GlyphTable parse_glyphs() {
  GlyphTable table{};
  for (int g = 0; g < kCount; ++g) {
    const char* s = kGlyphRows[g];
    for (int row = 0; row < kGlyphHeight; ++row) {
      std::uint8_t bits = 0;
      for (int col = 0; col < kGlyphWidth; ++col) {
        const char c = s[row * (kGlyphWidth + 1) + col];
        if (c != '#' && c != '.') throw std::logic_error("glyph rows use '#' and '.'");
        bits = static_cast<std::uint8_t>((bits << 1) | (c == '#' ? 1 : 0));
      }
      const char sep = s[row * (kGlyphWidth + 1) + kGlyphWidth];
      if (sep != (row + 1 < kGlyphHeight ? ' ' : '\0')) throw std::logic_error("8 rows of 5 columns, space separated");
      table[static_cast<std::size_t>(g)][static_cast<std::size_t>(row)] = bits;
    }
  }
  return table;
}
constexpr GlyphTable kGlyphs = parse_glyphs();

}  // namespace

const std::array<std::uint8_t, kGlyphHeight>* caption_glyph(char c) {
  const int code = static_cast<unsigned char>(c);
  if (code < kFirst || code >= kFirst + kCount) return nullptr;
  return &kGlyphs[static_cast<std::size_t>(code - kFirst)];
}

std::string caption_printable(std::string_view utf8) {
  std::string out;
  out.reserve(utf8.size());
  for (const char c : utf8) {
    const auto b = static_cast<unsigned char>(c);
    if (caption_glyph(c)) {
      out.push_back(c);
    } else if (c == '\t') {
      out.push_back(' ');
    } else if (b >= 0xc0) {
      out.push_back('?');  // the lead byte of a multi-byte code point; continuation bytes are dropped
    }
  }
  return out;
}

int caption_text_width(std::string_view text, int scale) {
  const auto n = static_cast<int>(caption_printable(text).size());
  return n == 0 ? 0 : (n * kGlyphAdvance - (kGlyphAdvance - kGlyphWidth)) * scale;
}

std::string fit_caption_text(std::string_view text, int max_width, int scale) {
  std::string s = caption_printable(text);
  if (caption_text_width(s, scale) <= max_width) return s;
  while (!s.empty() && caption_text_width(s + "...", scale) > max_width) s.pop_back();
  // Cut at a word boundary when one is near.
  if (const auto space = s.rfind(' '); space != std::string::npos && space >= s.size() / 2) s.resize(space);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return caption_text_width(s + "...", scale) <= max_width ? s + "..." : std::string();
}

int draw_caption_text(RgbImage& image, int x, int y, std::string_view text, int scale, Rgb8 color) {
  scale = std::max(1, scale);
  for (const char c : caption_printable(text)) {
    const auto& rows = *caption_glyph(c);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (!((rows[static_cast<std::size_t>(row)] >> (kGlyphWidth - 1 - col)) & 1)) continue;
        for (int dy = 0; dy < scale; ++dy) {
          const int py = y + row * scale + dy;
          if (py < 0 || py >= image.height) continue;
          for (int dx = 0; dx < scale; ++dx) {
            const int px = x + col * scale + dx;
            if (px < 0 || px >= image.width) continue;
            std::copy(color.begin(), color.end(), image.at(px, py));
          }
        }
      }
    }
    x += kGlyphAdvance * scale;
  }
  return x;
}

CaptionFont CaptionFont::standard(int scale) { return CaptionFont(CaptionTypeface::standard(), scale); }
CaptionFont CaptionFont::bitmap(int scale) { return CaptionFont(nullptr, scale); }

std::u32string CaptionFont::shown(std::string_view utf8) const {
  std::u32string kept;
  for (char32_t c : decode_utf8(utf8)) {
    if (c == U'\t') kept.push_back(U' ');
    else if (c >= 0x20 && c != 0x7f && !(c >= 0x80 && c < 0xa0)) kept.push_back(face_->covers(c) ? c : U'?');
  }
  return kept;
}

std::string CaptionFont::printable(std::string_view utf8) const {
  return face_ ? encode_utf8(shown(utf8)) : caption_printable(utf8);
}

int CaptionFont::width(std::string_view utf8) const {
  return face_ ? face_->width(shown(utf8), em()) : caption_text_width(utf8, scale_);
}

std::string CaptionFont::fit(std::string_view utf8, int max_width) const {
  if (!face_) return fit_caption_text(utf8, max_width, scale_);
  std::string s = printable(utf8);
  if (width(s) <= max_width) return s;
  auto pop_code_point = [&] {
    while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xc0) == 0x80) s.pop_back();
    if (!s.empty()) s.pop_back();
  };
  while (!s.empty() && width(s + "...") > max_width) pop_code_point();
  if (const auto space = s.rfind(' '); space != std::string::npos && space >= s.size() / 2) s.resize(space);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return width(s + "...") <= max_width ? s + "..." : std::string();
}

int CaptionFont::draw(RgbImage& image, int x, int y, std::string_view utf8, Rgb8 color) const {
  if (!face_) return draw_caption_text(image, x, y, utf8, scale_, color);
  return face_->draw(image, x, y + 7 * scale_, shown(utf8), em(), color);
}

void darken_rect(RgbImage& image, int x0, int y0, int x1, int y1, float opacity) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(image.width, x1);
  y1 = std::min(image.height, y1);
  const int keep = static_cast<int>(256.0f * (1.0f - std::clamp(opacity, 0.0f, 1.0f)));
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = image.at(x, y);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((p[k] * keep) >> 8);
    }
  }
}

}  // namespace t2s
