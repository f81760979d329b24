#pragma once
// The checkpoint container: one file holding a JSON header (format version, config, training state,
// normalisation stats, vocabulary, head model id) and the libtorch archive of weights, optimizer
// and RNG state. Layout, little-endian:
//   char[8] "T2SCKPT\0", u32 format version, u32 reserved (0), u64 header bytes, u64 archive bytes,
//   u32 CRC-32 of header + archive, header (UTF-8 JSON), archive (torch::serialize bytes)
// Torch-free: the archive is opaque bytes here.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace t2s {

inline constexpr unsigned kCheckpointVersion = 1;

struct CheckpointFile {
  nlohmann::json header;
  std::string archive;
};

// Writes atomically (temp file + rename).
void write_checkpoint_file(const std::filesystem::path& path, const CheckpointFile& file);
// Reads and verifies magic, version, sizes and CRC; InputError naming the file otherwise
// ("not a think2sing checkpoint", "truncated", "corrupt (checksum mismatch)", "format version N").
CheckpointFile read_checkpoint_file(const std::filesystem::path& path);

// header[key] (a JSON pointer such as "/train/window") as an int; InputError naming the file when
// it is missing, not an integer or out of int's range (a header is untrusted input).
int checkpoint_header_int(const CheckpointFile& file, const std::string& key, const std::filesystem::path& path);

}  // namespace t2s
