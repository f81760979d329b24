#include "think2sing/audio/audio-decoder.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

namespace t2s {
namespace {

std::string format_name(int format) {
  SF_FORMAT_INFO major{};
  major.format = format & SF_FORMAT_TYPEMASK;
  SF_FORMAT_INFO sub{};
  sub.format = format & SF_FORMAT_SUBMASK;
  std::string name = "unknown";
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &major, sizeof(major)) == 0 && major.name) name = major.name;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &sub, sizeof(sub)) == 0 && sub.name) name += std::string(" / ") + sub.name;
  return name;
}

// The frames a RIFF/WAVE file's `data` chunk declares, or -1 when `path` is not one or does not say.
// libsndfile clamps a declared length beyond the end of the file to what is there, so the promise is
// read here to tell the user about a file cut short.
std::int64_t wav_declared_frames(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char riff[12];
  if (!in.read(riff, 12) || std::memcmp(riff, "RIFF", 4) != 0 || std::memcmp(riff + 8, "WAVE", 4) != 0) return -1;
  auto u32 = [](const char* b) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(b[0])) | static_cast<std::uint32_t>(static_cast<unsigned char>(b[1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[2])) << 16 | static_cast<std::uint32_t>(static_cast<unsigned char>(b[3])) << 24;
  };
  std::uint32_t block_align = 0;
  for (int chunk = 0; chunk < 64; ++chunk) {
    char head[8];
    if (!in.read(head, 8)) return -1;
    const std::uint32_t size = u32(head + 4);
    if (std::memcmp(head, "fmt ", 4) == 0 && size >= 16) {
      char fmt_chunk[16];
      if (!in.read(fmt_chunk, 16)) return -1;
      block_align = static_cast<unsigned char>(fmt_chunk[12]) | static_cast<unsigned>(static_cast<unsigned char>(fmt_chunk[13])) << 8;
      in.seekg(size - 16 + (size & 1), std::ios::cur);
    } else if (std::memcmp(head, "data", 4) == 0) {
      if (block_align == 0 || size == 0xffffffffu) return -1;
      return size / block_align;
    } else {
      in.seekg(size + (size & 1), std::ios::cur);
    }
  }
  return -1;
}

}  // namespace

AudioDecoder::AudioDecoder(const std::filesystem::path& path) : path_(path) {
  const std::string shown = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(shown, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(shown, "is a directory, not an audio file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(shown, ec.message());
  if (size == 0) throw InputError(shown, "file is empty");

  SF_INFO sf{};
  file_ = sf_open(shown.c_str(), SFM_READ, &sf);
  if (!file_) {
    std::string why = sf_strerror(nullptr);
    // libsndfile says this of an mp3 with no frames; the file exists (checked above).
    if (why.find("does not exist") != std::string::npos) why = "no audio frames found";
    throw InputError(shown, "not a readable audio file (" + why + "); supported: wav, flac, ogg, opus, mp3, aiff and other libsndfile formats");
  }
  info_.sample_rate = sf.samplerate;
  info_.channels = sf.channels;
  info_.frames = sf.frames;
  info_.format = format_name(sf.format);
  // An mp3's frame count is an estimate from its first frames, not a promise.
  const bool mp3 = (sf.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG || (sf.format & SF_FORMAT_SUBMASK) == SF_FORMAT_MPEG_LAYER_III;
  declared_frames_ = mp3 ? 0 : std::max<std::int64_t>(sf.frames, wav_declared_frames(path));
  auto fail = [&](const std::string& problem) {
    sf_close(file_);
    file_ = nullptr;
    throw InputError(shown, problem);
  };
  if (sf.channels <= 0) fail("audio has no channels");
  if (sf.samplerate < kMinSampleRate || sf.samplerate > kMaxSampleRate) {
    fail("sample rate " + std::to_string(sf.samplerate) + " Hz is outside the supported 8000-192000 Hz");
  }
  // Float reads of integer files are scaled to [-1, 1]; of float files left as they are.
  sf_command(file_, SFC_SET_NORM_FLOAT, nullptr, SF_TRUE);
}

AudioDecoder::~AudioDecoder() {
  if (file_) sf_close(file_);
}

bool AudioDecoder::read_mid_side(std::vector<float>& mid, std::vector<float>& side, std::size_t max_frames) {
  const bool more = read_mono(mid, max_frames);
  side.clear();
  if (info_.channels < 2) return more;
  const auto channels = static_cast<std::size_t>(info_.channels);
  side.resize(mid.size());
  for (std::size_t i = 0; i < side.size(); ++i) side[i] = 0.5f * (interleaved_[i * channels] - interleaved_[i * channels + 1]);
  return more;
}

bool AudioDecoder::read_mono(std::vector<float>& mono, std::size_t max_frames) {
  const auto channels = static_cast<std::size_t>(info_.channels);
  interleaved_.resize(max_frames * channels);
  const sf_count_t got = sf_readf_float(file_, interleaved_.data(), static_cast<sf_count_t>(max_frames));
  if (got < 0 || sf_error(file_) != SF_ERR_NO_ERROR) {
    throw InputError(path_.string(), std::string("read error after ") + std::to_string(position_) +
                                         " samples: " + sf_strerror(file_));
  }
  // A float file may hold NaN or infinity: no analysis of it means anything, so it is the user's to fix.
  for (sf_count_t i = 0; i < got * static_cast<sf_count_t>(channels); ++i) {
    if (std::isfinite(interleaved_[i])) continue;
    const std::int64_t frame = position_ + i / static_cast<sf_count_t>(channels);
    throw InputError(path_.string(), fmt::format("sample {} of channel {} (at {:.3f} s) is {}; audio must hold finite samples",
                                                 frame, i % static_cast<sf_count_t>(channels) + 1,
                                                 static_cast<double>(frame) / info_.sample_rate,
                                                 std::isnan(interleaved_[i]) ? "NaN" : "infinite"));
  }
  if (static_cast<std::size_t>(got) < max_frames && !short_warned_ && position_ + got < declared_frames_) {
    short_warned_ = true;
    const double real = static_cast<double>(position_ + got) / info_.sample_rate;
    log_warn("{}: the header promises {:.3f} s of audio but the file holds {:.3f} s; reading the {:.3f} s that are there",
             path_.string(), static_cast<double>(declared_frames_) / info_.sample_rate, real, real);
  }
  mono.resize(static_cast<std::size_t>(got));
  if (channels == 1) {
    std::copy(interleaved_.begin(), interleaved_.begin() + got, mono.begin());
  } else {
    const float scale = 1.0f / static_cast<float>(channels);
    for (std::size_t i = 0; i < mono.size(); ++i) {
      float sum = 0.0f;
      for (std::size_t c = 0; c < channels; ++c) sum += interleaved_[i * channels + c];
      mono[i] = sum * scale;
    }
  }
  position_ += got;
  return got > 0;
}

AudioInfo probe_audio(const std::filesystem::path& path) { return AudioDecoder(path).info(); }

}  // namespace t2s
