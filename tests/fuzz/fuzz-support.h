#pragma once
// Shared by the fuzz targets: the input as text, and a scratch file for parsers that read a path.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace t2s::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Writes the input to a per-process file in /dev/shm (or the temp dir) and returns its path.
inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::filesystem::path dir =
      std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  const auto path = dir / ("t2s-fuzz-" + std::to_string(::getpid()) + ext);
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace t2s::fuzz
