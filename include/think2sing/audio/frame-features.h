#pragma once
// The per-frame audio features the generator consumes, at the motion frame rate
// (default 30 fps), and their binary file `features.t2sf` (see docs/FORMATS.md):
//
//   header, 32 bytes, little-endian:
//     char[4] magic "T2SF", u32 version (1, or 2 with the voice probability), u32 header_bytes (32),
//     f32 fps, u32 frames, u32 mel_bands, u32 columns (= mel_bands + 4; version 2: + 5), u32 reserved (0)
//   body: f32 [frames][columns], row-major, little-endian:
//     ln-mel power [mel_bands], f0_hz (0 = unvoiced), voicing (0-1), loudness_dbfs, onset_strength,
//     version 2 only: voice_probability (0-1, the singing-voice detector's, voice-detector.h)
//
// Frame k stands for time k / fps and pools the 10 ms analysis hops centred in
// [(k - 0.5) / fps, (k + 0.5) / fps); above 100 fps a frame without a hop repeats the
// nearest earlier one.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace t2s {

inline constexpr char kFrameFeaturesMagic[4] = {'T', '2', 'S', 'F'};
inline constexpr unsigned kFrameFeaturesVersion = 1;
inline constexpr unsigned kFrameFeaturesVoiceVersion = 2;  // with the voice_probability column
inline constexpr double kDefaultMotionFps = 30.0;

// Features of one 10 ms analysis hop (the rate every detector runs at).
struct HopFeature {
  float f0_hz = 0.0f;          // 0 when unvoiced
  float voicing = 0.0f;        // pitch confidence, 0 in silence
  float loudness_dbfs = 0.0f;  // RMS over 25 ms
  float onset_strength = 0.0f;
};

inline constexpr double kHopSeconds = 0.01;  // analysis hop: 160 samples at 16 kHz

struct FrameFeatures {
  double fps = kDefaultMotionFps;
  int mel_bands = 80;
  std::vector<float> log_mel;  // [frames() * mel_bands]
  std::vector<float> f0_hz;    // [frames()], 0 when fewer than half the hops are voiced
  std::vector<float> voicing;  // [frames()], mean hop voicing
  std::vector<float> loudness_dbfs;
  std::vector<float> onset_strength;  // max over the frame's hops
  std::vector<float> voice_probability;  // [frames()] mean over the frame's hops, or empty (no detector)

  std::size_t frames() const { return f0_hz.size(); }
  double time(std::size_t k) const { return static_cast<double>(k) / fps; }
  const float* mel(std::size_t k) const { return log_mel.data() + k * static_cast<std::size_t>(mel_bands); }
};

// Pools 10 ms hops into frames at `fps` as they arrive (streaming).
// Not thread-safe per object.
class FramePooler {
 public:
  FramePooler(double fps, int mel_bands);
  // Adds hop j (centred at j * kHopSeconds); hops must come in order.
  void add(const HopFeature& hop, const float* log_mel);
  // Emits the frames up to `duration` seconds (ceil(duration * fps) frames) and returns them.
  FrameFeatures finish(double duration);

 private:
  void emit_until(std::size_t frame);  // emits frames < frame
  FrameFeatures out_;
  std::size_t hop_index_ = 0;
  // Accumulator of the frame being built.
  std::vector<double> mel_sum_;
  std::vector<float> voiced_f0_;
  double power_sum_ = 0.0, voicing_sum_ = 0.0;
  float onset_max_ = 0.0f;
  int count_ = 0;
  HopFeature last_hop_;
  std::vector<float> last_mel_;
};

// Per-hop values (kHopSeconds apart) pooled into `frames` frames at `fps` by the rule above (the mean
// of the hops centred in a frame; a frame without one repeats the frame before).
std::vector<float> pool_hop_values(const std::vector<float>& hop_values, double fps, std::size_t frames);

// Serialises to the binary layout above (version 2 when voice_probability is set).
std::string encode_frame_features(const FrameFeatures& features);
// Parses the binary layout; throws InputError naming `source` when malformed.
FrameFeatures decode_frame_features(const std::string& bytes, const std::string& source);

// Writes `path` atomically / reads it (InputError when missing or malformed).
void write_frame_features(const std::filesystem::path& path, const FrameFeatures& features);
FrameFeatures read_frame_features(const std::filesystem::path& path);

// CSV for people and other tools: `time_s,f0_hz,voicing,loudness_dbfs,onset_strength`.
std::string frame_features_csv(const FrameFeatures& features);

}  // namespace t2s
