#include "think2sing/render/png-writer.h"

#include <zlib.h>

#include <cstdlib>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"

namespace t2s {
namespace {

void put_u32(std::string& out, std::uint32_t x) {
  out.push_back(static_cast<char>(x >> 24));
  out.push_back(static_cast<char>(x >> 16));
  out.push_back(static_cast<char>(x >> 8));
  out.push_back(static_cast<char>(x));
}

void put_chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.append(type, 4);
  out += data;
  const auto* bytes = reinterpret_cast<const Bytef*>(out.data() + start);
  put_u32(out, static_cast<std::uint32_t>(crc32(0L, bytes, static_cast<uInt>(out.size() - start))));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::string encode_png(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw InternalError("encode_png: image size does not match its pixels");
  }
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  // Filtered scanlines: for each row the filter (None, Sub, Up, Average, Paeth) with the smallest sum
  // of absolute residuals.
  std::string raw;
  raw.reserve((stride + 1) * image.height);
  std::vector<std::uint8_t> zero(stride, 0), best(stride), trial(stride);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.at(0, y);
    const std::uint8_t* up = y > 0 ? image.at(0, y - 1) : zero.data();
    long best_cost = -1;
    int best_filter = 0;
    for (int f = 0; f < 5; ++f) {
      long cost = 0;
      for (std::size_t i = 0; i < stride; ++i) {
        const int a = i >= 3 ? row[i - 3] : 0, b = up[i], c = i >= 3 ? up[i - 3] : 0;
        int pred = 0;
        switch (f) {
          case 1: pred = a; break;
          case 2: pred = b; break;
          case 3: pred = (a + b) / 2; break;
          case 4: pred = paeth(a, b, c); break;
          default: break;
        }
        trial[i] = static_cast<std::uint8_t>(row[i] - pred);
        cost += std::abs(static_cast<int>(static_cast<std::int8_t>(trial[i])));
      }
      if (best_cost < 0 || cost < best_cost) {
        best_cost = cost;
        best_filter = f;
        best.swap(trial);
      }
    }
    raw.push_back(static_cast<char>(best_filter));
    raw.append(reinterpret_cast<const char*>(best.data()), stride);
  }

  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string idat(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(idat.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 9) != Z_OK) {
    throw InternalError("encode_png: zlib compression failed");
  }
  idat.resize(size);

  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(image.width));
  put_u32(ihdr, static_cast<std::uint32_t>(image.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, adaptive filters, no interlace
  put_chunk(out, "IHDR", ihdr);
  put_chunk(out, "IDAT", idat);
  put_chunk(out, "IEND", "");
  return out;
}

void write_png(const std::filesystem::path& path, const RgbImage& image) { write_file_atomic(path, encode_png(image)); }

}  // namespace t2s
