#pragma once
// A TrueType face for captions (FreeType): any Unicode text the face covers, anti-aliased, so an
// LLM's free text or a user's edited description in any language draws as written. The standard
// face is DejaVu Sans (Debian's fonts-dejavu-core) or the file `$THINK2SING_CAPTION_FONT` names;
// without either, captions fall back to the built-in ASCII bitmap font (caption-font.h).
//
// Thread-safe: glyphs are rendered and cached under a lock.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/render/png-writer.h"

namespace t2s {

using Rgb8 = std::array<std::uint8_t, 3>;

class CaptionTypeface {
 public:
  // Throws InputError when `path` is not a font FreeType reads.
  explicit CaptionTypeface(const std::filesystem::path& path);
  ~CaptionTypeface();
  CaptionTypeface(const CaptionTypeface&) = delete;
  CaptionTypeface& operator=(const CaptionTypeface&) = delete;

  // The face captions use, loaded once: $THINK2SING_CAPTION_FONT, else DejaVu Sans; nullptr (with
  // one warning) when neither can be read.
  static const CaptionTypeface* standard();

  const std::filesystem::path& path() const { return path_; }
  // True when the face has a glyph for `c` (else it draws as '?').
  bool covers(char32_t c) const;
  // Advance width of `text` in pixels at an em of `px` pixels.
  int width(std::u32string_view text, int px) const;
  // Draws `text` with its baseline at `baseline`, starting at `x`, blending `color` by the glyphs'
  // coverage; clipped to the image. Returns the x after the text.
  int draw(RgbImage& image, int x, int baseline, std::u32string_view text, int px, Rgb8 color) const;

 private:
  struct Glyph;
  const Glyph& glyph(char32_t c, int px) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
};

}  // namespace t2s
