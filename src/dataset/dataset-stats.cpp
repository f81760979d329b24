#include "think2sing/dataset/dataset-stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/quantile.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/io/text-file.h"
#include "think2sing/motion/motion-file.h"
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
  std::map<std::string, std::vector<double>> disp, voice_f0;
  std::vector<float> neck;  // [frames x 3] over every clip, radians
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
    // The corpus clip's voice and band (synth's meta.json), and its neck angles.
    nlohmann::json meta;
    const std::filesystem::path source(r.source_dir);
    if (std::filesystem::exists(source / "meta.json")) {
      try {
        meta = nlohmann::json::parse(read_text_file(source / "meta.json"));
      } catch (const nlohmann::json::exception&) {
        meta = nlohmann::json::object();
      }
    }
    const std::string voice = meta.is_object() ? meta.value("voice", std::string("unknown")) : "unknown";
    ++s.voices[voice].clips;
    for (const auto& l : r.lines)
      if (l.descriptors.pitch_hz && *l.descriptors.pitch_hz > 0) voice_f0[voice].push_back(*l.descriptors.pitch_hz);
    if (meta.is_object() && meta.contains("band") && meta["band"].is_object()) {
      ++s.band_styles[meta["band"].value("style", std::string("unknown"))];
      ++s.soundfonts[meta["band"].value("soundfont", std::string("unknown"))];
    }
    if (std::filesystem::exists(data_dir / "clips" / r.name / "motion.npz")) {
      const MotionSequence m = read_motion(data_dir / "clips" / r.name / "motion.npz");
      neck.insert(neck.end(), m.neck_pose.begin(), m.neck_pose.begin() + static_cast<std::ptrdiff_t>(3 * m.frames()));
    }
  }
  for (auto& [voice, f0] : voice_f0) {
    std::sort(f0.begin(), f0.end());
    s.voices[voice].median_f0_hz = f0.empty() ? 0.0 : f0[f0.size() / 2];
  }
  // the model's rule for its neck knee (core/quantile.h), in degrees
  const std::vector<float> p99 = column_abs_quantile(neck, 3, 0.99), max = column_abs_quantile(neck, 3, 1.0);
  for (std::size_t a = 0; a < 3; ++a) {
    s.neck_p99_degrees[a] = p99[a] * 180.0 / M_PI;
    s.neck_max_degrees[a] = max[a] * 180.0 / M_PI;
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
  {
    auto st = db.prepare("SELECT COUNT(DISTINCT text) FROM lines WHERE text != ''");
    if (st.step()) s.distinct_line_texts = static_cast<int>(st.column_int(0));
    auto leak = db.prepare(
        "SELECT COUNT(DISTINCT l.text) FROM lines l JOIN clips c ON l.clip_id = c.id WHERE c.split = 'test' AND l.text != '' "
        "AND l.text IN (SELECT l2.text FROM lines l2 JOIN clips c2 ON l2.clip_id = c2.id WHERE c2.split != 'test')");
    if (leak.step()) s.test_line_texts_in_training = static_cast<int>(leak.column_int(0));
  }
  for (const char* col : {"volume_level", "pitch_level", "rate_level"}) {
    auto st = db.prepare(std::string("SELECT ") + col + ", COUNT(*) FROM lines WHERE " + col + " IS NOT NULL GROUP BY " + col);
    std::string name(col);
    name = name.substr(0, name.find('_'));
    while (st.step()) s.line_levels[name + "=" + st.column_text(0)] = static_cast<int>(st.column_int(1));
  }
  return s;
}

nlohmann::json dataset_stats_json(const DatasetStats& s) {
  nlohmann::json voices = nlohmann::json::object();
  for (const auto& [k, v] : s.voices) voices[k] = {{"clips", v.clips}, {"median_f0_hz", v.median_f0_hz}};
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
          {"skipped_annotations", s.skipped_annotations},
          {"distinct_line_texts", s.distinct_line_texts},
          {"test_line_texts_in_training", s.test_line_texts_in_training},
          {"voices", voices},
          {"band_styles", s.band_styles},
          {"soundfonts", s.soundfonts},
          {"neck_p99_degrees", s.neck_p99_degrees},
          {"neck_max_degrees", s.neck_max_degrees}};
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
  md += "\n| lyrics | value |\n| --- | --- |\n";
  md += "| distinct line texts | " + std::to_string(s.distinct_line_texts) + " |\n";
  md += "| test line texts also sung in training | " + std::to_string(s.test_line_texts_in_training) + " |\n";
  md += "\n## Voices and bands\n\n| voice | clips | median f0 (Hz) |\n| --- | --- | --- |\n";
  for (const auto& [k, v] : s.voices) md += "| " + k + " | " + std::to_string(v.clips) + " | " + fixed(v.median_f0_hz, 1) + " |\n";
  md += "\n| band style | clips |\n| --- | --- |\n";
  for (const auto& [k, v] : s.band_styles) md += "| " + k + " | " + std::to_string(v) + " |\n";
  for (const auto& [k, v] : s.soundfonts) md += "| SoundFont " + k + " | " + std::to_string(v) + " |\n";
  md += "\n## Neck angles over all frames (degrees)\n\n| axis | p99 | max |\n| --- | --- | --- |\n";
  const char* axes[3] = {"pitch", "yaw", "roll"};
  for (std::size_t a = 0; a < 3; ++a)
    md += std::string("| ") + axes[a] + " | " + fixed(s.neck_p99_degrees[a], 1) + " | " + fixed(s.neck_max_degrees[a], 1) + " |\n";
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
