#include "think2sing/dataset/clip-record.h"

#include <cstdint>

#include "think2sing/core/error.h"
#include "think2sing/io/json-integer.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
std::optional<double> opt_from(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

// An integer member that fits T: a record is a file on disk that anything may have written.
template <typename T>
T integer_at(const nlohmann::json& j, const char* key, const std::string& source) {
  const auto& v = j.at(key);
  if (auto x = json_integer<T>(v)) return *x;
  throw InputError(source, std::string("malformed clip record: '") + key + "' must be an integer in range, got " + v.dump());
}

}  // namespace

nlohmann::json clip_record_json(const ClipRecord& r) {
  nlohmann::json j;
  j["format_version"] = r.format_version;
  j["name"] = r.name;
  j["song_id"] = r.song_id;
  j["singer_id"] = r.singer_id;
  if (!r.split.empty()) j["split"] = r.split;
  j["source_dir"] = r.source_dir;
  if (!r.features_from.empty()) j["features_from"] = r.features_from;
  j["head_model"] = r.head_model;
  j["duration"] = r.duration;
  j["fps"] = r.fps;
  j["frames"] = r.frames;
  j["silence_rate"] = r.silence_rate;
  j["tempo_bpm"] = r.tempo_bpm;
  j["beats"] = r.beats;
  j["lines"] = nlohmann::json::array();
  for (const auto& l : r.lines) {
    j["lines"].push_back({{"start", l.start},
                          {"end", l.end},
                          {"text", l.text},
                          {"emotion", l.emotion},
                          {"syllables", l.syllables},
                          {"volume_dbfs", opt(l.descriptors.volume_dbfs)},
                          {"pitch_hz", opt(l.descriptors.pitch_hz)},
                          {"rate_syllables_per_s", opt(l.descriptors.rate_syllables_per_s)},
                          {"voiced_s", l.descriptors.voiced_s}});
  }
  j["subtitles"] = nlohmann::json::array();
  for (const auto& s : r.subtitles) {
    j["subtitles"].push_back({{"region", std::string(region_name(s.region))}, {"start", s.start}, {"end", s.end}, {"description", s.description}});
  }
  for (std::size_t k = 0; k < kDisplacementRegions.size(); ++k) j["displacement_mm"][kDisplacementRegions[k]] = r.displacement_mm[k];
  j["skipped"] = r.skipped;
  j["annotator_version"] = r.annotator_version;
  return j;
}

ClipRecord clip_record_from_json(const nlohmann::json& j, const std::string& source) {
  try {
    ClipRecord r;
    r.format_version = integer_at<int>(j, "format_version", source);
    if (r.format_version != 1) throw InputError(source, "unsupported record format version " + std::to_string(r.format_version));
    r.name = j.at("name").get<std::string>();
    r.song_id = j.at("song_id").get<std::string>();
    r.singer_id = j.at("singer_id").get<std::string>();
    r.split = j.value("split", std::string());
    if (!r.split.empty() && r.split != "train" && r.split != "test")
      throw InputError(source, "split must be \"train\" or \"test\", not \"" + r.split + "\"");
    r.source_dir = j.at("source_dir").get<std::string>();
    r.features_from = j.value("features_from", std::string());
    if (!r.features_from.empty() && r.features_from != "vocal" && r.features_from != "mix" && r.features_from != "separated")
      throw InputError(source, "features_from must be \"vocal\", \"mix\" or \"separated\", not \"" + r.features_from + "\"");
    r.head_model = j.at("head_model").get<std::string>();
    r.duration = j.at("duration").get<double>();
    r.fps = j.at("fps").get<double>();
    r.frames = integer_at<std::size_t>(j, "frames", source);
    r.silence_rate = j.at("silence_rate").get<double>();
    r.tempo_bpm = j.at("tempo_bpm").get<double>();
    r.beats = j.at("beats").get<std::vector<double>>();
    for (const auto& l : j.at("lines")) {
      LineRecord line;
      line.start = l.at("start").get<double>();
      line.end = l.at("end").get<double>();
      line.text = l.at("text").get<std::string>();
      line.emotion = l.at("emotion").get<std::string>();
      line.syllables = integer_at<int>(l, "syllables", source);
      line.descriptors.volume_dbfs = opt_from(l, "volume_dbfs");
      line.descriptors.pitch_hz = opt_from(l, "pitch_hz");
      line.descriptors.rate_syllables_per_s = opt_from(l, "rate_syllables_per_s");
      line.descriptors.voiced_s = l.at("voiced_s").get<double>();
      r.lines.push_back(std::move(line));
    }
    for (const auto& s : j.at("subtitles")) {
      MotionSubtitle sub;
      auto region = parse_region(s.at("region").get<std::string>());
      if (!region) throw InputError(source, "unknown region in subtitles");
      sub.region = *region;
      sub.start = s.at("start").get<double>();
      sub.end = s.at("end").get<double>();
      sub.description = s.at("description").get<std::string>();
      r.subtitles.push_back(std::move(sub));
    }
    for (std::size_t k = 0; k < kDisplacementRegions.size(); ++k) r.displacement_mm[k] = j.at("displacement_mm").at(kDisplacementRegions[k]).get<double>();
    r.skipped = j.at("skipped").get<std::vector<std::string>>();
    r.annotator_version = j.contains("annotator_version") ? integer_at<int>(j, "annotator_version", source) : 1;
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed clip record: ") + e.what());
  }
}

ClipRecord read_clip_record(const std::filesystem::path& path) {
  std::string text = read_text_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("not valid JSON: ") + e.what());
  }
  return clip_record_from_json(j, path.string());
}

}  // namespace t2s
