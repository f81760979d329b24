#include "think2sing/render/caption-typeface.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

namespace t2s {
namespace fs = std::filesystem;

struct CaptionTypeface::Glyph {
  int width = 0, rows = 0, left = 0, top = 0, advance = 0;
  std::vector<std::uint8_t> coverage;  // rows x width
};

struct CaptionTypeface::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::mutex mutex;
  std::map<std::pair<char32_t, int>, Glyph> cache;
};

CaptionTypeface::CaptionTypeface(const fs::path& path) : impl_(std::make_unique<Impl>()), path_(path) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw InternalError("FreeType did not initialise");
  if (FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face) != 0 || !impl_->face->charmap) {
    if (impl_->face) FT_Done_Face(impl_->face);
    FT_Done_FreeType(impl_->library);
    throw InputError(path.string(), "not a font FreeType reads (or one without a Unicode character map)");
  }
}

CaptionTypeface::~CaptionTypeface() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

const CaptionTypeface* CaptionTypeface::standard() {
  static const std::unique_ptr<CaptionTypeface> face = []() -> std::unique_ptr<CaptionTypeface> {
    std::vector<fs::path> candidates;
    if (const char* p = std::getenv("THINK2SING_CAPTION_FONT"); p && *p) candidates.emplace_back(p);
    candidates.emplace_back("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
    candidates.emplace_back("/usr/share/fonts/TTF/DejaVuSans.ttf");
    candidates.emplace_back("/usr/local/share/fonts/DejaVuSans.ttf");
    for (const auto& c : candidates) {
      std::error_code ec;
      if (!fs::is_regular_file(c, ec)) continue;
      try {
        return std::make_unique<CaptionTypeface>(c);
      } catch (const InputError& e) {
        log_warn("{}", e.what());
      }
    }
    log_warn("no caption font (install fonts-dejavu-core or set THINK2SING_CAPTION_FONT): captions are ASCII, other characters '?'");
    return nullptr;
  }();
  return face.get();
}

bool CaptionTypeface::covers(char32_t c) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return FT_Get_Char_Index(impl_->face, c) != 0;
}

const CaptionTypeface::Glyph& CaptionTypeface::glyph(char32_t c, int px) const {
  // Called with the lock held.
  auto [it, fresh] = impl_->cache.try_emplace({c, px});
  if (!fresh) return it->second;
  FT_Face face = impl_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
  FT_UInt index = FT_Get_Char_Index(face, c);
  if (index == 0) index = FT_Get_Char_Index(face, U'?');
  Glyph& g = it->second;
  if (FT_Load_Glyph(face, index, FT_LOAD_RENDER) != 0) return g;
  const FT_GlyphSlot slot = face->glyph;
  const FT_Bitmap& bm = slot->bitmap;
  g.width = static_cast<int>(bm.width);
  g.rows = static_cast<int>(bm.rows);
  g.left = slot->bitmap_left;
  g.top = slot->bitmap_top;
  g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
  g.coverage.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.rows));
  for (int y = 0; y < g.rows; ++y)
    std::copy_n(bm.buffer + static_cast<std::ptrdiff_t>(y) * bm.pitch, g.width, g.coverage.begin() + static_cast<std::ptrdiff_t>(y) * g.width);
  return g;
}

int CaptionTypeface::width(std::u32string_view text, int px) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  int w = 0;
  for (char32_t c : text) w += glyph(c, px).advance;
  return w;
}

int CaptionTypeface::draw(RgbImage& image, int x, int baseline, std::u32string_view text, int px, Rgb8 color) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (char32_t c : text) {
    const Glyph& g = glyph(c, px);
    for (int row = 0; row < g.rows; ++row) {
      const int py = baseline - g.top + row;
      if (py < 0 || py >= image.height) continue;
      for (int col = 0; col < g.width; ++col) {
        const int pxl = x + g.left + col;
        if (pxl < 0 || pxl >= image.width) continue;
        const int a = g.coverage[static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(col)];
        if (a == 0) continue;
        std::uint8_t* p = image.at(pxl, py);
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((p[k] * (255 - a) + color[static_cast<std::size_t>(k)] * a + 127) / 255);
      }
    }
    x += g.advance;
  }
  return x;
}

}  // namespace t2s
