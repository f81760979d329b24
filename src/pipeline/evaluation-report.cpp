#include "evaluation-report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"
#include "think2sing/report/svg-chart.h"

namespace t2s {
namespace fs = std::filesystem;

namespace {

// One curve per region for the report: the mean of the region's ARKit blendshape weights
// (brow*, eye*, mouth* + jaw*), the neck's pitch for the neck.
std::vector<double> region_curve(const MotionSequence& m, Region r) {
  std::vector<std::size_t> channels;
  const char* prefix = r == Region::kEyebrows ? "brow" : r == Region::kEyes ? "eye" : "mouth";
  for (std::size_t k = 0; k < m.expression_names.size(); ++k)
    if (m.expression_names[k].rfind(prefix, 0) == 0 || (r == Region::kMouth && m.expression_names[k].rfind("jaw", 0) == 0))
      channels.push_back(k);
  std::vector<double> y(m.frames(), 0.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    if (r == Region::kNeck) {
      y[t] = m.neck_pose[t * 3];
      continue;
    }
    for (std::size_t k : channels) y[t] += m.expression[t * m.num_expressions + k] / static_cast<double>(channels.size());
  }
  return y;
}

// Scaled to [0, 1] (a flat curve becomes 0).
std::vector<double> unit_range(std::vector<double> v) {
  if (v.empty()) return v;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double a = *lo, span = *hi - *lo;
  for (double& x : v) x = span > 0 ? (x - a) / span : 0.0;
  return v;
}

std::string fmt_opt(const std::optional<double>& v, const char* f = "{:.4f}") {
  return v ? fmt::format(fmt::runtime(f), *v) : "–";
}
}  // namespace

std::string report_html(const std::vector<EvaluationRow>& rows, const std::string& clip, const MotionSequence& gt,
                        const MotionSequence& generated, const FrameFeatures& features,
                        const std::vector<MotionSubtitle>& subtitles, const std::vector<double>& beats,
                        const std::string& table_md) {
  std::string html = "<!doctype html><html><head><meta charset=\"utf-8\"><title>think2sing eval</title>"
                     "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto}svg{display:block;margin:1em 0}"
                     "pre{background:#f4f4f4;padding:1em;overflow-x:auto}</style></head><body><h1>think2sing eval</h1><pre>" +
                     xml_escape(table_md) + "</pre>";
  std::vector<std::string> names;
  for (const auto& r : rows) names.push_back(r.name);
  auto bars = [&](const std::string& title, auto value) {
    BarSeries b{title, {}};
    for (const auto& r : rows) b.values.push_back(value(r.summary));
    html += svg_bar_chart(title, names, {b}, title);
  };
  bars("LVE (mm)", [](const MetricSummary& m) { return m.lve_mm; });
  bars("FVE (mm)", [](const MetricSummary& m) { return m.fve_mm; });
  bars("Freeze (%)", [](const MetricSummary& m) { return m.freeze_rate_percent; });
  bars("SND", [](const MetricSummary& m) { return m.fid ? m.fid->snd : 0.0; });
  bars("BA", [](const MetricSummary& m) { return m.ba.value_or(0.0); });
  html += "<h2>" + xml_escape(clip) + ": ground truth vs the model with GT subtitles</h2>";
  std::vector<double> time(std::min(gt.frames(), generated.frames()));
  for (std::size_t t = 0; t < time.size(); ++t) time[t] = t / gt.fps;
  auto cut = [&](std::vector<double> v) {
    v.resize(time.size());
    return v;
  };
  for (Region r : kAllRegions) {
    std::vector<Band> bands;
    for (const auto& sub : subtitles)
      if (sub.region == r) bands.push_back({sub.start, sub.end, sub.description});
    const std::string what = r == Region::kNeck ? "neck pitch (rad)" : "mean blendshape weight";
    html += svg_line_chart(std::string(region_name(r)) + ": " + what,
                           {{"ground truth", time, cut(region_curve(gt, r))}, {"generated", time, cut(region_curve(generated, r))}},
                           "seconds", what, bands);
  }
  std::vector<double> loud(features.loudness_dbfs.begin(), features.loudness_dbfs.end());
  for (double& l : loud) l = std::max(l, -60.0);
  std::vector<double> jaw(generated.frames());
  for (std::size_t t = 0; t < jaw.size(); ++t) jaw[t] = generated.jaw_pose[t * 3];
  html += svg_line_chart("jaw opening (generated) vs vocal loudness, music beats as markers",
                         {{"jaw opening (scaled)", time, cut(unit_range(jaw))}, {"loudness (scaled)", time, cut(unit_range(loud))}},
                         "seconds", "0-1", {}, beats);
  return html + "</body></html>\n";
}


std::string metrics_markdown(const std::vector<EvaluationRow>& rows, const std::string& title) {
  std::string md = "# " + title + "\n\n";
  md += "| method | LVE (mm) ↓ | FVE (mm) ↓ | Freeze (%) ↓ | FID_fm ↓ | FID_Δfm ↓ | SND ↓ | FDD (10⁻²) ↓ | BA ↑ | "
        "lip-sync r ↑ | adherence F1 ↑ | params |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows) {
    const auto& s = r.summary;
    md += fmt::format("| {} | {:.3f} | {:.3f} | {:.1f} | {} | {} | {} | {:.2f} | {} | {} | {} | {} |\n", r.name,
                      s.lve_mm, s.fve_mm, s.freeze_rate_percent, s.fid ? fmt::format("{:.4f}", s.fid->fid_fm) : "–",
                      s.fid ? fmt::format("{:.5f}", s.fid->fid_delta_fm) : "–",
                      s.fid ? fmt::format("{:.4f}", s.fid->snd) : "–", s.fdd_paper(), fmt_opt(s.ba), fmt_opt(s.lip_sync, "{:.3f}"),
                      s.adherence && s.adherence->mean_f1() ? fmt::format("{:.3f}", *s.adherence->mean_f1()) : "–",
                      r.parameters > 0 ? fmt::format("{:.2f} M", r.parameters / 1e6) : "–");
  }
  if (!rows.empty()) {
    const auto& s = rows.front().summary;
    md += fmt::format("\nGround-truth references: Freeze {:.1f} %, BA {}, lip-sync r {}, adherence F1 {}.\n",
                      s.gt_freeze_rate_percent, fmt_opt(s.gt_ba), fmt_opt(s.gt_lip_sync, "{:.3f}"),
                      s.gt_adherence && s.gt_adherence->mean_f1() ? fmt::format("{:.3f}", *s.gt_adherence->mean_f1()) : "–");
  }
  md += "\nConventions: docs/METRICS.md.\n";
  return md;
}

std::string row_file_name(const std::string& row_name) {
  std::string out;
  for (char ch : row_name) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) {
      out += c;
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "row" : out;
}

namespace {
// Every number of a metrics object by its path ("adherence/eyebrows/f1").
void flatten_numbers(const nlohmann::json& j, const std::string& prefix, std::map<std::string, double>* out) {
  if (j.is_number()) {
    (*out)[prefix] = j.get<double>();
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten_numbers(v, prefix.empty() ? k : prefix + "/" + k, out);
  }
}
}  // namespace

nlohmann::json run_evaluation_seeds(const EvaluationRequest& request, const std::vector<std::uint64_t>& seeds,
                                    const Progress& progress) {
  if (seeds.empty()) throw UserError("eval: no sampling seeds");
  // row -> metric path -> the values over the seeds, in seed order
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  const auto analyses = request.analyses ? request.analyses : std::make_shared<SongAnalyses>();
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    EvaluationRequest q = request;
    q.analyses = analyses;
    q.seed = seeds[i];
    q.output_dir = request.output_dir / ("seed-" + std::to_string(seeds[i]));
    const auto rows = run_evaluation(q, ProgressFn([&](std::int64_t step, std::int64_t total, std::string_view what) {
      progress(static_cast<std::int64_t>(i) * total + step, static_cast<std::int64_t>(seeds.size()) * total, what);
    }));
    for (const auto& row : rows) {
      if (!values.count(row.name)) order.push_back(row.name);
      std::map<std::string, double> flat;
      flatten_numbers(nlohmann::json::parse(metric_summary_json(row.summary)), "", &flat);
      for (const auto& [k, v] : flat) values[row.name][k].push_back(v);
    }
  }
  nlohmann::json out = {{"seeds", seeds}, {"guidance", request.guidance}, {"region_guidance", request.region_guidance},
                        {"split", request.split},
                        {"data", request.data_dir.string()}, {"rows", nlohmann::json::array()}};
  for (const auto& name : order) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [k, v] : values[name]) {
      double mean = 0.0, ss = 0.0;
      for (double x : v) mean += x;
      mean /= static_cast<double>(v.size());
      for (double x : v) ss += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
      metrics[k] = {{"mean", mean}, {"sd", sd}, {"values", v}};
    }
    out["rows"].push_back({{"name", name}, {"metrics", metrics}});
  }
  // the main columns as mean ± sd
  const std::pair<const char*, const char*> columns[] = {
      {"LVE (mm)", "lve_mm"}, {"FVE (mm)", "fve_mm"}, {"Freeze (%)", "freeze_rate_percent"}, {"FID_fm", "fid_fm"},
      {"SND", "snd"}, {"FDD (10⁻²)", "fdd_paper"}, {"adherence F1", "adherence/mean_f1"},
      {"eyebrows", "adherence/eyebrows/f1"}, {"eyes", "adherence/eyes/f1"}, {"mouth", "adherence/mouth/f1"},
      {"neck", "adherence/neck/f1"}};
  GenerateOptions g;
  g.guidance = request.guidance;
  g.region_guidance = request.region_guidance;
  std::string md = fmt::format("Mean ± sd over {} sampling seeds ({} split, {} clips, guidance eyebrows {}, eyes {}, mouth {}, neck {}):\n\n| method |",
                               seeds.size(), request.split, values.begin()->second.at("sequences").front(), g.region_weight(0),
                               g.region_weight(1), g.region_weight(2), g.region_weight(3));
  for (const auto& c : columns) md += fmt::format(" {} |", c.first);
  md += "\n| --- |";
  for (std::size_t i = 0; i < std::size(columns); ++i) md += " --- |";
  md += "\n";
  for (const auto& row : out["rows"]) {
    md += "| " + row["name"].get<std::string>() + " |";
    for (const auto& c : columns) {
      const auto& m = row["metrics"];
      md += m.contains(c.second) ? fmt::format(" {:.3f} ± {:.3f} |", m[c.second]["mean"].get<double>(), m[c.second]["sd"].get<double>())
                                 : std::string(" – |");
    }
    md += "\n";
  }
  fs::create_directories(request.output_dir);
  write_file_atomic(request.output_dir / "seeds.json", out.dump(2) + "\n");
  write_file_atomic(request.output_dir / "seeds.md", md);
  return out;
}
}  // namespace t2s
