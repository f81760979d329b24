#include "think2sing/io/zip.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50;
constexpr std::uint32_t kCentralSig = 0x02014b50;
constexpr std::uint32_t kEndSig = 0x06054b50;
constexpr std::uint32_t kZip64EndSig = 0x06064b50;
constexpr std::uint32_t kZip64LocatorSig = 0x07064b50;

std::uint16_t rd16(const std::string& b, std::uint64_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | (static_cast<unsigned char>(b[at + 1]) << 8));
}
std::uint32_t rd32(const std::string& b, std::uint64_t at) {
  return static_cast<std::uint32_t>(rd16(b, at)) | (static_cast<std::uint32_t>(rd16(b, at + 2)) << 16);
}
std::uint64_t rd64(const std::string& b, std::uint64_t at) {
  return static_cast<std::uint64_t>(rd32(b, at)) | (static_cast<std::uint64_t>(rd32(b, at + 4)) << 32);
}
void wr16(std::string& b, std::uint16_t v) {
  b += static_cast<char>(v & 0xff);
  b += static_cast<char>(v >> 8);
}
void wr32(std::string& b, std::uint32_t v) {
  wr16(b, static_cast<std::uint16_t>(v & 0xffff));
  wr16(b, static_cast<std::uint16_t>(v >> 16));
}

}  // namespace

ZipReader::ZipReader(const std::filesystem::path& path, std::uint64_t max_archive_bytes)
    : bytes_(read_binary_file(path, max_archive_bytes)), source_(path.string()) {
  parse();
}

ZipReader::ZipReader(std::string bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {
  parse();
}

void ZipReader::parse() {
  const std::uint64_t n = bytes_.size();
  auto bad = [this](const std::string& what) { return InputError(source_, "not a valid .npz/zip archive: " + what); };
  if (n < 22) throw bad(n == 0 ? "file is empty" : "file is too short");
  // The end-of-central-directory record is in the last 64 KiB + 22 bytes.
  std::uint64_t eocd = n;
  std::uint64_t lo = n > 65557 ? n - 65557 : 0;
  for (std::uint64_t i = n - 22 + 1; i-- > lo;) {
    if (rd32(bytes_, i) == kEndSig) {
      eocd = i;
      break;
    }
  }
  if (eocd == n) throw bad("no end-of-central-directory record (truncated?)");
  std::uint64_t count = rd16(bytes_, eocd + 10);
  std::uint64_t cd_size = rd32(bytes_, eocd + 12);
  std::uint64_t cd_offset = rd32(bytes_, eocd + 16);
  if ((count == 0xffff || cd_offset == 0xffffffff || cd_size == 0xffffffff) && eocd >= 20 &&
      rd32(bytes_, eocd - 20) == kZip64LocatorSig) {
    std::uint64_t z64 = rd64(bytes_, eocd - 20 + 8);
    if (z64 + 56 > n || rd32(bytes_, z64) != kZip64EndSig) throw bad("broken zip64 end record");
    count = rd64(bytes_, z64 + 32);
    cd_size = rd64(bytes_, z64 + 40);
    cd_offset = rd64(bytes_, z64 + 48);
  }
  if (cd_offset > n || cd_size > n - cd_offset) throw bad("central directory lies outside the file");
  if (count > cd_size / 46 + 1) throw bad("member count does not fit the central directory");
  std::uint64_t p = cd_offset;
  for (std::uint64_t k = 0; k < count; ++k) {
    if (p + 46 > n || rd32(bytes_, p) != kCentralSig) throw bad("broken central directory entry");
    ZipMember m;
    std::uint16_t flags = rd16(bytes_, p + 8);
    m.method = rd16(bytes_, p + 10);
    m.crc32 = rd32(bytes_, p + 16);
    m.compressed_size = rd32(bytes_, p + 20);
    m.size = rd32(bytes_, p + 24);
    std::uint16_t name_len = rd16(bytes_, p + 28);
    std::uint16_t extra_len = rd16(bytes_, p + 30);
    std::uint16_t comment_len = rd16(bytes_, p + 32);
    m.local_header_offset = rd32(bytes_, p + 42);
    if (p + 46 + name_len + extra_len + comment_len > n) throw bad("central directory entry runs past the end");
    m.name = bytes_.substr(p + 46, name_len);
    if (flags & 1) throw bad("member '" + m.name + "' is encrypted");
    // zip64 extra field: the fields that are 0xffffffff above follow, in order.
    std::uint64_t e = p + 46 + name_len;
    std::uint64_t e_end = e + extra_len;
    while (e + 4 <= e_end) {
      std::uint16_t id = rd16(bytes_, e);
      std::uint16_t len = rd16(bytes_, e + 2);
      if (e + 4 + len > e_end) break;
      if (id == 0x0001) {
        std::uint64_t q = e + 4;
        auto take = [&](std::uint64_t* field) {
          if (q + 8 <= e + 4 + len) {
            *field = rd64(bytes_, q);
            q += 8;
          }
        };
        if (m.size == 0xffffffff) take(&m.size);
        if (m.compressed_size == 0xffffffff) take(&m.compressed_size);
        if (m.local_header_offset == 0xffffffff) take(&m.local_header_offset);
      }
      e += 4 + len;
    }
    if (m.method != 0 && m.method != 8) {
      throw bad("member '" + m.name + "' uses unsupported compression method " + std::to_string(m.method));
    }
    members_.push_back(std::move(m));
    p += 46 + name_len + extra_len + comment_len;
  }
}

const ZipMember* ZipReader::find(std::string_view name) const {
  for (const auto& m : members_)
    if (m.name == name) return &m;
  return nullptr;
}

std::string ZipReader::read(const ZipMember& m, std::uint64_t max_size) const {
  const std::uint64_t n = bytes_.size();
  auto bad = [&](const std::string& what) { return InputError(source_, "member '" + m.name + "': " + what); };
  if (m.size > max_size) {
    throw bad("uncompressed size " + std::to_string(m.size) + " bytes exceeds the limit of " + std::to_string(max_size));
  }
  std::uint64_t h = m.local_header_offset;
  if (h + 30 > n || rd32(bytes_, h) != kLocalSig) throw bad("broken local header");
  std::uint64_t data = h + 30 + rd16(bytes_, h + 26) + rd16(bytes_, h + 28);
  if (data > n || m.compressed_size > n - data) throw bad("data runs past the end of the file (truncated?)");
  std::string out;
  if (m.method == 0) {
    if (m.compressed_size != m.size) throw bad("stored member with inconsistent sizes");
    out = bytes_.substr(data, m.size);
  } else {
    z_stream zs{};
    if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw InternalError("zlib inflateInit2 failed");
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes_.data() + data));
    zs.avail_in = static_cast<uInt>(m.compressed_size);
    // Inflate in 1 MiB steps: memory follows what the stream produces, not what the header claims
    // (a 1 KB file declaring a 2 GiB member must not cost 2 GiB).
    std::uint64_t produced = 0;
    int rc = Z_OK;
    while (rc == Z_OK && produced < m.size) {
      const std::uint64_t grow = std::min<std::uint64_t>(m.size - produced, 1u << 20);
      out.resize(produced + grow);
      zs.next_out = reinterpret_cast<Bytef*>(out.data() + produced);
      zs.avail_out = static_cast<uInt>(grow);
      rc = inflate(&zs, Z_NO_FLUSH);
      produced = zs.total_out;
    }
    // At the declared size the stream must end: more output is a lie (zip bomb or corruption).
    bool more = false;
    if (rc == Z_OK && produced == m.size) {
      unsigned char probe = 0;
      zs.next_out = &probe;
      zs.avail_out = 1;
      rc = inflate(&zs, Z_FINISH);
      more = zs.avail_out == 0;
    }
    inflateEnd(&zs);
    out.resize(produced);
    if (more) throw bad("inflates to more than its declared size");
    if (rc != Z_STREAM_END || produced != m.size) throw bad("corrupt deflate data");
  }
  auto crc = static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size())));
  if (crc != m.crc32) throw bad("CRC-32 mismatch (corrupt file)");
  return out;
}

void ZipWriter::add(const std::string& name, std::string_view data, bool compress) {
  if (data.size() >= 0xffffffffu) throw InternalError("zip member '" + name + "' too large (zip64 writing unsupported)");
  Entry e;
  e.member.name = name;
  e.member.size = data.size();
  e.member.crc32 = static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
  if (compress) {
    z_stream zs{};
    if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
      throw InternalError("zlib deflateInit2 failed");
    }
    e.payload.resize(deflateBound(&zs, static_cast<uLong>(data.size())));
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    zs.avail_in = static_cast<uInt>(data.size());
    zs.next_out = reinterpret_cast<Bytef*>(e.payload.data());
    zs.avail_out = static_cast<uInt>(e.payload.size());
    int rc = deflate(&zs, Z_FINISH);
    e.payload.resize(zs.total_out);
    deflateEnd(&zs);
    if (rc != Z_STREAM_END) throw InternalError("zlib deflate failed");
    e.member.method = 8;
  } else {
    e.payload.assign(data);
    e.member.method = 0;
  }
  e.member.compressed_size = e.payload.size();
  entries_.push_back(std::move(e));
}

std::string ZipWriter::finish() const {
  std::string out;
  std::string central;
  const std::uint16_t dos_time = 0, dos_date = (0 << 9) | (1 << 5) | 1;  // 1980-01-01 00:00
  for (const auto& e : entries_) {
    const auto& m = e.member;
    std::uint64_t offset = out.size();
    if (offset >= 0xffffffffu) throw InternalError("zip archive too large (zip64 writing unsupported)");
    wr32(out, kLocalSig);
    wr16(out, 20);
    wr16(out, 0);
    wr16(out, m.method);
    wr16(out, dos_time);
    wr16(out, dos_date);
    wr32(out, m.crc32);
    wr32(out, static_cast<std::uint32_t>(m.compressed_size));
    wr32(out, static_cast<std::uint32_t>(m.size));
    wr16(out, static_cast<std::uint16_t>(m.name.size()));
    wr16(out, 0);
    out += m.name;
    out += e.payload;

    wr32(central, kCentralSig);
    wr16(central, 20);
    wr16(central, 20);
    wr16(central, 0);
    wr16(central, m.method);
    wr16(central, dos_time);
    wr16(central, dos_date);
    wr32(central, m.crc32);
    wr32(central, static_cast<std::uint32_t>(m.compressed_size));
    wr32(central, static_cast<std::uint32_t>(m.size));
    wr16(central, static_cast<std::uint16_t>(m.name.size()));
    wr16(central, 0);
    wr16(central, 0);
    wr16(central, 0);
    wr16(central, 0);
    wr32(central, 0);
    wr32(central, static_cast<std::uint32_t>(offset));
    central += m.name;
  }
  std::uint64_t cd_offset = out.size();
  out += central;
  wr32(out, kEndSig);
  wr16(out, 0);
  wr16(out, 0);
  wr16(out, static_cast<std::uint16_t>(entries_.size()));
  wr16(out, static_cast<std::uint16_t>(entries_.size()));
  wr32(out, static_cast<std::uint32_t>(central.size()));
  wr32(out, static_cast<std::uint32_t>(cd_offset));
  wr16(out, 0);
  return out;
}

}  // namespace t2s
