#include "think2sing/audio/acoustic-descriptors.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

namespace t2s {

const char* level_name(Level level) {
  switch (level) {
    case Level::kLow: return "low";
    case Level::kModerate: return "moderate";
    case Level::kHigh: return "high";
  }
  return "moderate";
}

AcousticDescriptors describe_line(const std::vector<HopFeature>& hops, const std::vector<Phrase>& phrases,
                                  double gate, double start, double end, int syllables) {
  AcousticDescriptors d;
  const auto first = static_cast<std::ptrdiff_t>(std::max(0.0, std::ceil(start / kHopSeconds - 1e-9)));
  const auto last = std::min(static_cast<std::ptrdiff_t>(hops.size()),
                             static_cast<std::ptrdiff_t>(std::ceil(end / kHopSeconds - 1e-9)));
  double level_sum = 0.0;
  std::vector<double> f0;
  for (std::ptrdiff_t j = first; j < last; ++j) {
    const auto& h = hops[j];
    if (h.f0_hz > 0.0f && h.loudness_dbfs >= gate) {
      level_sum += h.loudness_dbfs;
      f0.push_back(h.f0_hz);
    }
  }
  if (!f0.empty()) {
    d.volume_dbfs = level_sum / static_cast<double>(f0.size());
    d.pitch_hz = central_pitch_hz(f0);
  }
  d.voiced_s = active_seconds(phrases, start, end);
  if (syllables > 0 && d.voiced_s > 0.0) d.rate_syllables_per_s = syllables / d.voiced_s;
  return d;
}

Level LevelThresholds::classify(double value) const {
  if (value < p25) return Level::kLow;
  if (value > p75) return Level::kHigh;
  return Level::kModerate;
}

double central_pitch_hz(std::vector<double> f0) {
  if (f0.empty()) return 0.0;
  std::sort(f0.begin(), f0.end());
  // The middle half, in semitones (one value: itself).
  const std::size_t n = f0.size();
  const std::size_t lo = n / 4, hi = std::max(lo + 1, n - n / 4);
  double sum = 0.0;
  for (std::size_t i = lo; i < hi; ++i) sum += std::log2(f0[i]);
  return std::exp2(sum / static_cast<double>(hi - lo));
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

namespace {

// `widen(median)` gives the narrowest [p25, p75] allowed around the median.
template <typename Widen>
LevelThresholds thresholds_of(const std::vector<AcousticDescriptors>& lines,
                              std::optional<double> AcousticDescriptors::*field, Widen widen) {
  std::vector<double> v;
  for (const auto& l : lines) {
    if (l.*field) v.push_back(*(l.*field));
  }
  if (v.empty()) return {};
  LevelThresholds t{percentile(v, 0.25), percentile(v, 0.75)};
  const LevelThresholds narrowest = widen(percentile(v, 0.5));
  t.p25 = std::min(t.p25, narrowest.p25);
  t.p75 = std::max(t.p75, narrowest.p75);
  return t;
}

LevelThresholds pair_from_json(const nlohmann::json& j, const char* key, const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 2 || !j[key][0].is_number() ||
      !j[key][1].is_number()) {
    throw UserError(fmt::format("{}: \"{}\" must be an array [p25, p75] of two numbers", source, key));
  }
  LevelThresholds t{j[key][0].get<double>(), j[key][1].get<double>()};
  if (t.p25 > t.p75) throw UserError(fmt::format("{}: \"{}\" has p25 > p75", source, key));
  return t;
}

}  // namespace

DescriptorThresholds singer_thresholds(const std::vector<AcousticDescriptors>& lines) {
  DescriptorThresholds t;
  t.volume_dbfs = thresholds_of(lines, &AcousticDescriptors::volume_dbfs, [](double m) {
    return LevelThresholds{m - kMinLevelSpread.volume_db / 2, m + kMinLevelSpread.volume_db / 2};
  });
  t.pitch_hz = thresholds_of(lines, &AcousticDescriptors::pitch_hz, [](double m) {
    const double half = std::exp2(kMinLevelSpread.pitch_semitones / 24.0);
    return LevelThresholds{m / half, m * half};
  });
  t.rate_syllables_per_s = thresholds_of(lines, &AcousticDescriptors::rate_syllables_per_s, [](double m) {
    return LevelThresholds{m * (1 - kMinLevelSpread.rate_relative / 2), m * (1 + kMinLevelSpread.rate_relative / 2)};
  });
  t.source = "singer";
  return t;
}

void discretise(std::vector<AcousticDescriptors>& lines, const DescriptorThresholds& t) {
  for (auto& l : lines) {
    l.volume = l.volume_dbfs ? std::optional(t.volume_dbfs.classify(*l.volume_dbfs)) : std::nullopt;
    l.pitch = l.pitch_hz ? std::optional(t.pitch_hz.classify(*l.pitch_hz)) : std::nullopt;
    l.rate = l.rate_syllables_per_s ? std::optional(t.rate_syllables_per_s.classify(*l.rate_syllables_per_s))
                                    : std::nullopt;
  }
}

nlohmann::json thresholds_to_json(const DescriptorThresholds& t) {
  const auto pair = [](const LevelThresholds& l) {
    const auto r = [](double v) { return std::round(v * 1e4) / 1e4; };
    return nlohmann::json::array({r(l.p25), r(l.p75)});
  };
  return {{"source", t.source},
          {"volume_dbfs", pair(t.volume_dbfs)},
          {"pitch_hz", pair(t.pitch_hz)},
          {"rate_syllables_per_s", pair(t.rate_syllables_per_s)}};
}

DescriptorThresholds thresholds_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw UserError(source + ": acoustic thresholds must be a JSON object");
  DescriptorThresholds t;
  t.volume_dbfs = pair_from_json(j, "volume_dbfs", source);
  t.pitch_hz = pair_from_json(j, "pitch_hz", source);
  t.rate_syllables_per_s = pair_from_json(j, "rate_syllables_per_s", source);
  t.source = "global";
  return t;
}

DescriptorThresholds load_thresholds(const std::filesystem::path& path) {
  const std::string text = read_text_file(path, 1u << 20);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UserError(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  // A thresholds object may sit inside a dataset/model manifest under "acoustic_thresholds".
  if (j.is_object() && j.contains("acoustic_thresholds")) j = j["acoustic_thresholds"];
  return thresholds_from_json(j, path.string());
}

}  // namespace t2s
