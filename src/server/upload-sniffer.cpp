#include "think2sing/server/upload-sniffer.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "think2sing/io/text-file.h"

namespace t2s {

std::optional<AudioContainer> sniff_audio(std::string_view h) {
  if (h.size() < kSniffBytes) return std::nullopt;
  if (h.substr(0, 4) == "RIFF" && h.substr(8, 4) == "WAVE") return AudioContainer::kWav;
  if (h.substr(0, 4) == "fLaC") return AudioContainer::kFlac;
  if (h.substr(0, 4) == "OggS") return AudioContainer::kOgg;
  if (h.substr(0, 3) == "ID3") return AudioContainer::kMp3;
  // MPEG audio frame header: 11 sync bits, a valid version (not 01), layer (not 00) and bitrate
  // index (not 1111) and sampling rate (not 11).
  const auto b0 = static_cast<unsigned char>(h[0]);
  const auto b1 = static_cast<unsigned char>(h[1]);
  const auto b2 = static_cast<unsigned char>(h[2]);
  if (b0 == 0xFF && (b1 & 0xE0) == 0xE0 && ((b1 >> 3) & 3) != 1 && ((b1 >> 1) & 3) != 0 && (b2 >> 4) != 0xF &&
      ((b2 >> 2) & 3) != 3)
    return AudioContainer::kMp3;
  return std::nullopt;
}

std::string_view audio_extension(AudioContainer c) {
  switch (c) {
    case AudioContainer::kWav: return "wav";
    case AudioContainer::kFlac: return "flac";
    case AudioContainer::kOgg: return "ogg";
    case AudioContainer::kMp3: return "mp3";
  }
  return "bin";
}

std::string_view audio_mime_type(AudioContainer c) {
  switch (c) {
    case AudioContainer::kWav: return "audio/wav";
    case AudioContainer::kFlac: return "audio/flac";
    case AudioContainer::kOgg: return "audio/ogg";
    case AudioContainer::kMp3: return "audio/mpeg";
  }
  return "application/octet-stream";
}

std::optional<std::string> lyrics_problem(std::string_view bytes) {
  if (bytes.find('\0') != std::string_view::npos) return std::string("not a text file (it has NUL bytes)");
  if (auto bad = find_invalid_utf8(bytes)) return fmt::format("not UTF-8 text (invalid byte at offset {})", *bad);
  return std::nullopt;
}

std::string_view lyrics_extension(std::string_view name) {
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return "txt";
  std::string ext(name.substr(dot + 1));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "lrc") return "lrc";
  if (ext == "srt") return "srt";
  return "txt";
}

}  // namespace t2s
