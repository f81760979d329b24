#include "think2sing/audio/frame-features.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "think2sing/audio/loudness.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

static_assert(std::endian::native == std::endian::little, "frame feature files are written little-endian");
constexpr std::size_t kHeaderBytes = 32;
constexpr std::size_t kMaxFeatureFileBytes = std::size_t{2} << 30;

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
T get(const std::string& in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  return value;
}

}  // namespace

FramePooler::FramePooler(double fps, int mel_bands) : mel_sum_(mel_bands, 0.0), last_mel_(mel_bands, 0.0f) {
  if (!(fps > 0.0) || fps > 1000.0) throw UserError(fmt::format("frame rate {} fps is outside (0, 1000]", fps));
  out_.fps = fps;
  out_.mel_bands = mel_bands;
}

void FramePooler::emit_until(std::size_t frame) {
  const auto bands = static_cast<std::size_t>(out_.mel_bands);
  while (out_.frames() < frame) {
    if (count_ == 0) {
      // No hop centred in this frame: repeat the nearest earlier hop.
      out_.log_mel.insert(out_.log_mel.end(), last_mel_.begin(), last_mel_.end());
      out_.f0_hz.push_back(last_hop_.f0_hz);
      out_.voicing.push_back(last_hop_.voicing);
      out_.loudness_dbfs.push_back(last_hop_.loudness_dbfs);
      out_.onset_strength.push_back(0.0f);
      continue;
    }
    for (std::size_t b = 0; b < bands; ++b) out_.log_mel.push_back(static_cast<float>(mel_sum_[b] / count_));
    float f0 = 0.0f;
    if (2 * voiced_f0_.size() >= static_cast<std::size_t>(count_)) {
      auto mid = voiced_f0_.begin() + voiced_f0_.size() / 2;
      std::nth_element(voiced_f0_.begin(), mid, voiced_f0_.end());
      f0 = *mid;
    }
    out_.f0_hz.push_back(f0);
    out_.voicing.push_back(static_cast<float>(voicing_sum_ / count_));
    out_.loudness_dbfs.push_back(static_cast<float>(power_to_dbfs(power_sum_ / count_)));
    out_.onset_strength.push_back(onset_max_);
    std::fill(mel_sum_.begin(), mel_sum_.end(), 0.0);
    voiced_f0_.clear();
    power_sum_ = voicing_sum_ = 0.0;
    onset_max_ = 0.0f;
    count_ = 0;
  }
}

void FramePooler::add(const HopFeature& hop, const float* log_mel) {
  const double t = static_cast<double>(hop_index_++) * kHopSeconds;
  const auto frame = static_cast<std::size_t>(std::floor(t * out_.fps + 0.5 + 1e-9));
  emit_until(frame);
  for (std::size_t b = 0; b < mel_sum_.size(); ++b) mel_sum_[b] += log_mel[b];
  if (hop.f0_hz > 0.0f) voiced_f0_.push_back(hop.f0_hz);
  power_sum_ += std::pow(10.0, hop.loudness_dbfs / 10.0);
  voicing_sum_ += hop.voicing;
  onset_max_ = std::max(onset_max_, hop.onset_strength);
  ++count_;
  last_hop_ = hop;
  std::copy(log_mel, log_mel + last_mel_.size(), last_mel_.begin());
}

FrameFeatures FramePooler::finish(double duration) {
  const auto frames = static_cast<std::size_t>(std::ceil(std::max(0.0, duration) * out_.fps - 1e-9));
  if (count_ > 0 && out_.frames() < frames) emit_until(out_.frames() + 1);
  emit_until(frames);
  // Hops past the last frame (rounding at the end) are dropped.
  const auto bands = static_cast<std::size_t>(out_.mel_bands);
  out_.log_mel.resize(frames * bands);
  for (auto* v : {&out_.f0_hz, &out_.voicing, &out_.loudness_dbfs, &out_.onset_strength}) v->resize(frames);
  return std::move(out_);
}

std::vector<float> pool_hop_values(const std::vector<float>& hop_values, double fps, std::size_t frames) {
  std::vector<double> sum(frames, 0.0);
  std::vector<std::size_t> count(frames, 0);
  for (std::size_t j = 0; j < hop_values.size(); ++j) {
    // the frame FramePooler::add gives hop j
    const auto k = static_cast<std::size_t>(std::floor(static_cast<double>(j) * kHopSeconds * fps + 0.5 + 1e-9));
    if (k >= frames) break;
    sum[k] += hop_values[j];
    ++count[k];
  }
  std::vector<float> out(frames, 0.0f);
  for (std::size_t k = 0; k < frames; ++k)
    out[k] = count[k] > 0 ? static_cast<float>(sum[k] / static_cast<double>(count[k])) : k > 0 ? out[k - 1] : 0.0f;
  return out;
}

std::string encode_frame_features(const FrameFeatures& f) {
  const auto frames = f.frames();
  const bool voice = !f.voice_probability.empty();
  if (voice && f.voice_probability.size() != frames)
    throw InternalError(fmt::format("{} voice probabilities for {} frames", f.voice_probability.size(), frames));
  const auto columns = static_cast<std::size_t>(f.mel_bands) + (voice ? 5 : 4);
  std::string out;
  out.reserve(kHeaderBytes + frames * columns * 4);
  out.append(kFrameFeaturesMagic, 4);
  put<std::uint32_t>(out, voice ? kFrameFeaturesVoiceVersion : kFrameFeaturesVersion);
  put<std::uint32_t>(out, kHeaderBytes);
  put<float>(out, static_cast<float>(f.fps));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(frames));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(f.mel_bands));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(columns));
  put<std::uint32_t>(out, 0);
  for (std::size_t k = 0; k < frames; ++k) {
    out.append(reinterpret_cast<const char*>(f.mel(k)), static_cast<std::size_t>(f.mel_bands) * 4);
    put<float>(out, f.f0_hz[k]);
    put<float>(out, f.voicing[k]);
    put<float>(out, f.loudness_dbfs[k]);
    put<float>(out, f.onset_strength[k]);
    if (voice) put<float>(out, f.voice_probability[k]);
  }
  return out;
}

FrameFeatures decode_frame_features(const std::string& bytes, const std::string& source) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kFrameFeaturesMagic, 4) != 0) {
    throw InputError(source, "not a think2sing frame-feature file (no T2SF header)");
  }
  const auto version = get<std::uint32_t>(bytes, 4);
  if (version != kFrameFeaturesVersion && version != kFrameFeaturesVoiceVersion) {
    throw InputError(source, fmt::format("frame-feature file version {} is not supported (expected {} or {})", version,
                                         kFrameFeaturesVersion, kFrameFeaturesVoiceVersion));
  }
  const std::uint32_t extra = version == kFrameFeaturesVoiceVersion ? 5 : 4;
  const auto header = get<std::uint32_t>(bytes, 8);
  FrameFeatures f;
  f.fps = get<float>(bytes, 12);
  const auto frames = get<std::uint32_t>(bytes, 16);
  f.mel_bands = static_cast<int>(get<std::uint32_t>(bytes, 20));
  const auto columns = get<std::uint32_t>(bytes, 24);
  if (header < kHeaderBytes || !(f.fps > 0.0) || f.mel_bands <= 0 || f.mel_bands > 1024 ||
      columns != static_cast<std::uint32_t>(f.mel_bands) + extra) {
    throw InputError(source, "corrupt frame-feature header");
  }
  const std::size_t expected = header + static_cast<std::size_t>(frames) * columns * 4;
  if (bytes.size() != expected) {
    throw InputError(source, fmt::format("frame-feature file has {} bytes, its header promises {}", bytes.size(),
                                         expected));
  }
  const auto bands = static_cast<std::size_t>(f.mel_bands);
  f.log_mel.resize(frames * bands);
  for (auto* v : {&f.f0_hz, &f.voicing, &f.loudness_dbfs, &f.onset_strength}) v->resize(frames);
  if (extra == 5) f.voice_probability.resize(frames);
  const char* row = bytes.data() + header;
  for (std::size_t k = 0; k < frames; ++k, row += columns * 4) {
    std::memcpy(f.log_mel.data() + k * bands, row, bands * 4);
    std::memcpy(&f.f0_hz[k], row + bands * 4, 4);
    std::memcpy(&f.voicing[k], row + bands * 4 + 4, 4);
    std::memcpy(&f.loudness_dbfs[k], row + bands * 4 + 8, 4);
    std::memcpy(&f.onset_strength[k], row + bands * 4 + 12, 4);
    if (extra == 5) std::memcpy(&f.voice_probability[k], row + bands * 4 + 16, 4);
  }
  return f;
}

void write_frame_features(const std::filesystem::path& path, const FrameFeatures& features) {
  write_file_atomic(path, encode_frame_features(features));
}

FrameFeatures read_frame_features(const std::filesystem::path& path) {
  return decode_frame_features(read_binary_file(path, kMaxFeatureFileBytes), path.string());
}

std::string frame_features_csv(const FrameFeatures& f) {
  const bool voice = f.voice_probability.size() == f.frames() && f.frames() > 0;
  std::string out = voice ? "time_s,f0_hz,voicing,loudness_dbfs,onset_strength,voice_probability\n"
                          : "time_s,f0_hz,voicing,loudness_dbfs,onset_strength\n";
  for (std::size_t k = 0; k < f.frames(); ++k) {
    out += fmt::format("{:.4f},{:.2f},{:.3f},{:.2f},{:.4f}", f.time(k), f.f0_hz[k], f.voicing[k], f.loudness_dbfs[k],
                       f.onset_strength[k]);
    out += voice ? fmt::format(",{:.3f}\n", f.voice_probability[k]) : std::string("\n");
  }
  return out;
}

}  // namespace t2s
