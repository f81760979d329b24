#pragma once
// PNG output: 8-bit RGB, zlib-compressed, adaptive row filters (as libpng's default heuristic).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace t2s {

// An RGB image, row-major, 3 bytes per pixel, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // [height * width * 3]

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* at(int x, int y) { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
  const std::uint8_t* at(int x, int y) const { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
};

// The bytes of a PNG file. Deterministic: the same image always gives the same bytes.
std::string encode_png(const RgbImage& image);

// Writes a PNG atomically (throws UserError when the directory is not writable).
void write_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace t2s
