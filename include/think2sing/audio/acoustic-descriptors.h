#pragma once
// The paper's acoustic description D_s = {volume, pitch, rate} of one sung line (§Acoustic
// Description): volume = mean RMS loudness (dBFS) over the line's voiced hops, pitch = median
// f0 (Hz) over them (see central_pitch_hz), rate = syllables per second of vocal activity. Each is discretised to
// low / moderate / high by the 25th and 75th percentiles of a singer's lines, or, for an
// unseen singer, by global thresholds stored with a dataset or model.
// Thread-safe (pure functions).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/vocal-activity.h"

namespace t2s {

enum class Level { kLow, kModerate, kHigh };
const char* level_name(Level level);  // "low", "moderate", "high"

struct AcousticDescriptors {
  std::optional<double> volume_dbfs;  // nullopt: no voiced hop in the line
  std::optional<double> pitch_hz;
  std::optional<double> rate_syllables_per_s;  // nullopt: no text or no vocal activity
  double voiced_s = 0.0;                        // seconds of vocal activity in the line
  std::optional<Level> volume, pitch, rate;     // set by discretise()
};

// The narrowest moderate band a singer's percentiles may give: lines that differ by less than
// this are all "moderate" instead of being split into levels by measurement noise.
struct MinLevelSpread {
  double volume_db = 2.0;
  double pitch_semitones = 1.0;
  double rate_relative = 0.10;  // of the median rate
};
inline constexpr MinLevelSpread kMinLevelSpread{};

// Raw descriptors of [start, end) from the 10 ms hops and the detected phrases; a hop counts
// as voiced when it has an f0 and is at least `gate_dbfs` loud (see vocal_gate_dbfs).
// syllables <= 0 leaves the rate unset.
AcousticDescriptors describe_line(const std::vector<HopFeature>& hops, const std::vector<Phrase>& phrases,
                                  double gate_dbfs, double start, double end, int syllables);

// Low/high boundaries of one descriptor.
struct LevelThresholds {
  double p25 = 0.0;
  double p75 = 0.0;
  Level classify(double value) const;  // < p25 low, > p75 high, else moderate
};

struct DescriptorThresholds {
  LevelThresholds volume_dbfs, pitch_hz, rate_syllables_per_s;
  std::string source = "singer";  // "singer" (this singer's lines) or "global"
};

// The 25th/75th percentiles (linear interpolation) of each descriptor over the lines that have it,
// widened around the median to at least kMinLevelSpread. Lines without a value are ignored;
// a descriptor no line has gets {0, 0}.
DescriptorThresholds singer_thresholds(const std::vector<AcousticDescriptors>& lines);

// Sets the levels of every line from `thresholds`.
void discretise(std::vector<AcousticDescriptors>& lines, const DescriptorThresholds& thresholds);

// JSON: {"source": "global", "volume_dbfs": [p25, p75], "pitch_hz": [..], "rate_syllables_per_s": [..]}
nlohmann::json thresholds_to_json(const DescriptorThresholds& thresholds);
// Throws UserError "SOURCE: ..." when a field is missing or p25 > p75.
DescriptorThresholds thresholds_from_json(const nlohmann::json& j, const std::string& source);
// Reads a thresholds file (InputError when unreadable, UserError when malformed).
DescriptorThresholds load_thresholds(const std::filesystem::path& path);

// The line's pitch: the median of its voiced f0, taken as the interquartile mean in semitones,
// which equals the median for a steady note and, unlike the sample median, does not jump from
// one note to another when a line's notes split evenly. Returns Hz; 0 for no values.
double central_pitch_hz(std::vector<double> f0);

// p in [0, 1] with linear interpolation between order statistics; values must be non-empty.
double percentile(std::vector<double> values, double p);

}  // namespace t2s
