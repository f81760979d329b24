#include "think2sing/model/checkpoint-file.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/io/json-integer.h"
#include <fstream>
#include <iterator>

namespace t2s {
namespace {
constexpr char kMagic[8] = {'T', '2', 'S', 'C', 'K', 'P', 'T', '\0'};
constexpr std::size_t kFixed = 8 + 4 + 4 + 8 + 8 + 4;

template <typename T>
void put(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}
template <typename T>
T get(const std::string& in, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return static_cast<T>(v);
}
std::uint32_t crc_of(const std::string& a, const std::string& b) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(a.data()), a.size());
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(b.data()), b.size());
  return static_cast<std::uint32_t>(crc);
}
}  // namespace

void write_checkpoint_file(const std::filesystem::path& path, const CheckpointFile& file) {
  const std::string header = file.header.dump();
  std::string out(kMagic, 8);
  put<std::uint32_t>(out, kCheckpointVersion);
  put<std::uint32_t>(out, 0);
  put<std::uint64_t>(out, header.size());
  put<std::uint64_t>(out, file.archive.size());
  put<std::uint32_t>(out, crc_of(header, file.archive));
  out += header;
  out += file.archive;
  write_file_atomic(path, out);
}

CheckpointFile read_checkpoint_file(const std::filesystem::path& path) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string(), "cannot open checkpoint");
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (bytes.size() < kFixed || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw InputError(path.string(), "not a think2sing checkpoint");
  const auto version = get<std::uint32_t>(bytes, 8);
  if (version != kCheckpointVersion)
    throw InputError(path.string(), "checkpoint format version " + std::to_string(version) + " (this build reads " +
                                        std::to_string(kCheckpointVersion) + ")");
  const auto hn = get<std::uint64_t>(bytes, 16), an = get<std::uint64_t>(bytes, 24);
  const auto crc = get<std::uint32_t>(bytes, 32);
  if (hn > bytes.size() || an > bytes.size() || kFixed + hn + an != bytes.size())
    throw InputError(path.string(), "checkpoint is truncated or has trailing bytes");
  CheckpointFile f;
  std::string header = bytes.substr(kFixed, hn);
  f.archive = bytes.substr(kFixed + hn, an);
  if (crc_of(header, f.archive) != crc) throw InputError(path.string(), "checkpoint is corrupt (checksum mismatch)");
  try {
    f.header = nlohmann::json::parse(header);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("checkpoint header: ") + e.what());
  }
  return f;
}

int checkpoint_header_int(const CheckpointFile& file, const std::string& key, const std::filesystem::path& path) {
  const nlohmann::json::json_pointer at(key);
  if (!file.header.contains(at)) throw InputError(path.string(), "checkpoint header: " + key + " is missing");
  if (auto x = json_integer<int>(file.header.at(at))) return *x;
  throw InputError(path.string(), "checkpoint header: " + key + " must be an integer in int's range, got " + file.header.at(at).dump());
}

}  // namespace t2s
