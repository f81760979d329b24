#pragma once
// A minimal ZIP archive reader/writer, enough for NumPy's .npz (stored or deflated
// members, zip64 records as Python's zipfile writes them). Hostile archives are refused:
// every member's inflated size is bounded and checked against its CRC-32.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

struct ZipMember {
  std::string name;
  std::uint16_t method = 0;  // 0 stored, 8 deflate
  std::uint32_t crc32 = 0;
  std::uint64_t compressed_size = 0;
  std::uint64_t size = 0;
  std::uint64_t local_header_offset = 0;
};

class ZipReader {
 public:
  // Reads the whole archive into memory (at most `max_archive_bytes`) and parses its
  // central directory. Throws InputError naming `path` on any inconsistency.
  explicit ZipReader(const std::filesystem::path& path, std::uint64_t max_archive_bytes = 1ull << 30);
  // Parses an archive already in memory; `source` names it in errors.
  ZipReader(std::string bytes, std::string source);

  const std::vector<ZipMember>& members() const { return members_; }
  const ZipMember* find(std::string_view name) const;

  // Returns the member's uncompressed bytes; refuses members larger than `max_size`.
  std::string read(const ZipMember& member, std::uint64_t max_size = 1ull << 30) const;

 private:
  void parse();
  std::string bytes_;
  std::string source_;
  std::vector<ZipMember> members_;
};

class ZipWriter {
 public:
  // Adds a member; `compress` deflates it (like np.savez_compressed), else it is stored.
  void add(const std::string& name, std::string_view data, bool compress = false);
  // Returns the finished archive. Deterministic: fixed timestamps, members in insertion order.
  std::string finish() const;

 private:
  struct Entry {
    ZipMember member;
    std::string payload;
  };
  std::vector<Entry> entries_;
};

}  // namespace t2s
