#pragma once
// `think2sing dataset stats`: what a dataset holds, in the paper's terms (dataset section):
// duration, clips, singers, silence rate, motion-subtitle counts per region and per meaning,
// per-region landmark displacement (the expressiveness comparison), line emotions and levels.
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace t2s {

struct DatasetStats {
  double hours = 0.0;
  int clips = 0;
  int songs = 0;
  int singers = 0;
  int train_clips = 0, test_clips = 0;
  double silence_rate = 0.0;  // clips' non-vocal / all segments, weighted by clip duration
  std::map<std::string, int> subtitles_per_region;
  std::map<std::string, int> subtitles_per_meaning;  // "eyebrows:brow_raise:strongly", "neck:sway", ...
  std::map<std::string, double> displacement_mm;     // region -> mean over clips
  std::map<std::string, double> displacement_p95_mm;
  std::map<std::string, int> line_emotions;
  std::map<std::string, int> line_levels;            // "volume=high", ...
  int skipped_annotations = 0;                       // clips whose face could not be annotated
};

DatasetStats compute_dataset_stats(const std::filesystem::path& data_dir);

nlohmann::json dataset_stats_json(const DatasetStats& stats);
std::string dataset_stats_markdown(const DatasetStats& stats);

// Writes stats.json, stats.md, subtitles.svg and displacement.svg into `out_dir`.
void write_dataset_stats(const DatasetStats& stats, const std::filesystem::path& out_dir);

}  // namespace t2s
