#include "think2sing/dataset/dataset-stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/report/svg-chart.h"

namespace t2s {
namespace {

std::string meaning_key(Region region, const std::string& description) {
  std::string key(region_name(region));
  auto m = parse_meaning(region, description);
  if (!m) return key + ":unparsed";
  for (auto k : m->kinds) key += ":" + std::string(motion_kind_name(k));
  if (m->intensity == MotionIntensity::kStrongly) key += ":strongly";
  if (m->intensity == MotionIntensity::kSlightly) key += ":slightly";
  return key;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

DatasetStats compute_dataset_stats(const std::filesystem::path& data_dir) {
  const auto index = data_dir / "index.sqlite";
  if (!std::filesystem::exists(index)) throw InputError(index.string(), "no such file (run 'think2sing dataset build' first)");
  DatasetStats s;
  auto records = read_clip_records(data_dir);
  std::set<std::string> songs, singers;
  double nonvocal = 0.0, segments = 0.0;
  std::map<std::string, std::vector<double>> disp;
  for (const auto& r : records) {
    ++s.clips;
    s.hours += r.duration / 3600.0;
    songs.insert(r.song_id);
    singers.insert(r.singer_id);
    // Each clip's silence rate (non-vocal / all segments), weighted by the clip's duration.
    segments += r.duration;
    nonvocal += r.duration * r.silence_rate;
    for (const auto& sub : r.subtitles) {
      ++s.subtitles_per_region[std::string(region_name(sub.region))];
      ++s.subtitles_per_meaning[meaning_key(sub.region, sub.description)];
    }
    if (r.skipped.empty()) {
      for (std::size_t k = 0; k < kDisplacementRegions.size(); ++k) disp[kDisplacementRegions[k]].push_back(r.displacement_mm[k]);
    } else {
      ++s.skipped_annotations;
    }
    for (const auto& l : r.lines) {
      if (!l.emotion.empty()) ++s.line_emotions[l.emotion];
    }
  }
  for (Region r : kAllRegions) s.subtitles_per_region.emplace(std::string(region_name(r)), 0);
  s.songs = static_cast<int>(songs.size());
  s.singers = static_cast<int>(singers.size());
  s.silence_rate = segments > 0 ? nonvocal / segments : 0.0;
  for (auto& [region, v] : disp) {
    double sum = 0;
    for (double x : v) sum += x;
    s.displacement_mm[region] = v.empty() ? 0.0 : sum / v.size();
    std::sort(v.begin(), v.end());
    s.displacement_p95_mm[region] = v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * v.size())) - 1)];
  }
  Database db(index, false);
  auto split = db.prepare("SELECT split, COUNT(*) FROM clips GROUP BY split");
  while (split.step()) (split.column_text(0) == "test" ? s.test_clips : s.train_clips) = static_cast<int>(split.column_int(1));
  for (const char* col : {"volume_level", "pitch_level", "rate_level"}) {
    auto st = db.prepare(std::string("SELECT ") + col + ", COUNT(*) FROM lines WHERE " + col + " IS NOT NULL GROUP BY " + col);
    std::string name(col);
    name = name.substr(0, name.find('_'));
    while (st.step()) s.line_levels[name + "=" + st.column_text(0)] = static_cast<int>(st.column_int(1));
  }
  return s;
}

nlohmann::json dataset_stats_json(const DatasetStats& s) {
  return {{"hours", s.hours},
          {"clips", s.clips},
          {"songs", s.songs},
          {"singers", s.singers},
          {"train_clips", s.train_clips},
          {"test_clips", s.test_clips},
          {"silence_rate", s.silence_rate},
          {"subtitles_per_region", s.subtitles_per_region},
          {"subtitles_per_meaning", s.subtitles_per_meaning},
          {"displacement_mm", s.displacement_mm},
          {"displacement_p95_mm", s.displacement_p95_mm},
          {"line_emotions", s.line_emotions},
          {"line_levels", s.line_levels},
          {"skipped_annotations", s.skipped_annotations}};
}

std::string dataset_stats_markdown(const DatasetStats& s) {
  std::string md = "# Dataset statistics\n\n| quantity | value |\n| --- | --- |\n";
  md += "| duration | " + fixed(s.hours, 3) + " h |\n";
  md += "| clips (train / test) | " + std::to_string(s.clips) + " (" + std::to_string(s.train_clips) + " / " + std::to_string(s.test_clips) + ") |\n";
  md += "| songs | " + std::to_string(s.songs) + " |\n";
  md += "| singers | " + std::to_string(s.singers) + " |\n";
  md += "| silence rate | " + fixed(100.0 * s.silence_rate, 2) + " % |\n";
  if (s.skipped_annotations) md += "| clips without face annotation | " + std::to_string(s.skipped_annotations) + " |\n";
  md += "\n## Motion subtitles per region\n\n| region | subtitles |\n| --- | --- |\n";
  for (const auto& [k, v] : s.subtitles_per_region) md += "| " + k + " | " + std::to_string(v) + " |\n";
  md += "\n## Motion subtitles per meaning\n\n| meaning | subtitles |\n| --- | --- |\n";
  for (const auto& [k, v] : s.subtitles_per_meaning) md += "| " + k + " | " + std::to_string(v) + " |\n";
  md += "\n## Landmark displacement from neutral (global and neck pose zeroed)\n\n| region | mean (mm) | p95 over clips (mm) |\n| --- | --- | --- |\n";
  for (const auto& [k, v] : s.displacement_mm) md += "| " + k + " | " + fixed(v, 3) + " | " + fixed(s.displacement_p95_mm.at(k), 3) + " |\n";
  md += "\n## Lines\n\n| emotion | lines |\n| --- | --- |\n";
  for (const auto& [k, v] : s.line_emotions) md += "| " + k + " | " + std::to_string(v) + " |\n";
  md += "\n| level | lines |\n| --- | --- |\n";
  for (const auto& [k, v] : s.line_levels) md += "| " + k + " | " + std::to_string(v) + " |\n";
  return md;
}

void write_dataset_stats(const DatasetStats& s, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  write_file_atomic(out / "stats.json", dataset_stats_json(s).dump(2) + "\n");
  write_file_atomic(out / "stats.md", dataset_stats_markdown(s));
  std::vector<std::string> cats;
  BarSeries counts{"subtitles", {}};
  for (const auto& [k, v] : s.subtitles_per_meaning) {
    cats.push_back(k);
    counts.values.push_back(v);
  }
  write_file_atomic(out / "subtitles.svg", svg_bar_chart("Motion subtitles per meaning", cats, {counts}, "count"));
  std::vector<std::string> regions;
  BarSeries mean{"mean", {}}, p95{"p95 over clips", {}};
  for (const auto& [k, v] : s.displacement_mm) {
    regions.push_back(k);
    mean.values.push_back(v);
    p95.values.push_back(s.displacement_p95_mm.at(k));
  }
  write_file_atomic(out / "displacement.svg", svg_bar_chart("Landmark displacement from neutral", regions, {mean, p95}, "mm"));
}

}  // namespace t2s
