#include "think2sing/io/npz.h"

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/io/zip.h"

namespace t2s {

namespace {
constexpr std::uint64_t kMaxNpzBytes = 2ull << 30;     // archive on disk
constexpr std::uint64_t kMaxMemberBytes = 2ull << 30;  // one inflated array
constexpr std::uint64_t kMaxTotalBytes = 4ull << 30;   // all inflated arrays
}  // namespace

std::map<std::string, NpyArray> read_npz(const std::filesystem::path& path) {
  ZipReader zip(path, kMaxNpzBytes);
  std::map<std::string, NpyArray> arrays;
  std::uint64_t total = 0;
  for (const auto& m : zip.members()) {
    std::string key = m.name;
    if (key.size() > 4 && key.compare(key.size() - 4, 4, ".npy") == 0) key.resize(key.size() - 4);
    total += m.size;
    if (total > kMaxTotalBytes) throw InputError(path.string(), "arrays inflate to more than 4 GiB (zip bomb?)");
    std::string bytes = zip.read(m, kMaxMemberBytes);
    arrays[key] = parse_npy(bytes, path.string() + ":" + key);
  }
  if (arrays.empty()) throw InputError(path.string(), "archive holds no arrays");
  return arrays;
}

void write_npz(const std::filesystem::path& path, const std::map<std::string, NpyArray>& arrays, bool compress) {
  ZipWriter zip;
  for (const auto& [key, array] : arrays) zip.add(key + ".npy", serialize_npy(array), compress);
  write_file_atomic(path, zip.finish());
}

}  // namespace t2s
