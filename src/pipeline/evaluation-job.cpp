#include "think2sing/pipeline/evaluation-job.h"

#include <fmt/format.h>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/head/head-model.h"
#include "think2sing/model/generator.h"
#include "think2sing/model/model-bundle.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/retrieval/agra-index.h"

namespace t2s {
namespace fs = std::filesystem;

namespace {
struct Row {
  std::string name;
  std::int64_t parameters = 0;
  std::vector<MetricSet> pairs;
  std::unique_ptr<MotionFeatureMoments> generated;
};

// The clip's lines as Sing-CoT's query: levels from the index's global thresholds.
SingCotInput query_lines(const ClipRecord& rec, const AgraIndex& index) {
  SingCotInput in;
  in.duration = rec.duration;
  std::vector<AcousticDescriptors> d;
  for (const auto& l : rec.lines) d.push_back(l.descriptors);
  discretise(d, index.thresholds());
  for (std::size_t i = 0; i < rec.lines.size(); ++i) {
    AnalyzedLine a;
    a.start = rec.lines[i].start;
    a.end = rec.lines[i].end;
    a.text = rec.lines[i].text;
    a.syllables = rec.lines[i].syllables;
    a.descriptors = d[i];
    in.lines.push_back(a);
  }
  return in;
}

std::string fmt_opt(const std::optional<double>& v, const char* f = "{:.4f}") {
  return v ? fmt::format(fmt::runtime(f), *v) : "–";
}
}  // namespace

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

std::vector<EvaluationRow> run_evaluation(const EvaluationRequest& q, const Progress& progress) {
  const ModelBundle bundle = resolve_model(q.model);
  const Generator generator = Generator::load(bundle.model);
  if (bundle.index.empty()) throw UserError("eval: the model '" + bundle.model.string() + "' has no AGRA index beside it");
  const AgraIndex index(bundle.index);
  std::vector<std::pair<std::string, Generator>> extras;
  for (const auto& [name, path] : q.extra_models) extras.emplace_back(name, Generator::load(path));
  const auto head = load_head_model(generator.head_model());
  const std::vector<std::string> clips = dataset_clips(q.data_dir, q.split);
  if (clips.empty()) throw UserError("eval: dataset '" + q.data_dir.string() + "' has no " + q.split + " clips");

  const std::size_t E = head->num_expressions();
  std::vector<Row> rows;
  auto add_row = [&](std::string name, std::int64_t params) {
    rows.push_back({std::move(name), params, {}, std::make_unique<MotionFeatureMoments>(E)});
  };
  add_row("mean GT (static)", 0);
  add_row("Think2Sing, GT subtitles", generator.parameters());
  add_row("Think2Sing, Sing-CoT subtitles (offline)", generator.parameters());
  for (const auto& [name, g] : extras) add_row(name + ", GT subtitles", g.parameters());
  MotionFeatureMoments gt_moments(E);

  GenerateOptions g;
  g.seed = q.seed;
  auto backend = make_offline_reasoner();
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const fs::path dir = q.data_dir / "clips" / clips[c];
    const ClipRecord rec = read_clip_record(dir / "record.json");
    const MotionSequence gt = read_motion(dir / "motion.npz");
    if (gt.head_model != generator.head_model())
      throw UserError("eval: clip '" + clips[c] + "' is on head '" + gt.head_model + "', the model on '" +
                      generator.head_model() + "'");
    const FrameFeatures features = read_frame_features(dir / "features.t2sf");
    gt_moments.add(gt);
    SingCotOptions cot;
    const SingCotResult reasoned = run_sing_cot(query_lines(rec, index), &index, *backend, cot);

    std::vector<std::pair<MotionSequence, const std::vector<MotionSubtitle>*>> generated;
    generated.push_back({mean_gt_sequence(gt), nullptr});
    generated.push_back({generator.generate(features, rec.subtitles, g), &rec.subtitles});
    generated.push_back({generator.generate(features, reasoned.subtitles, g), &reasoned.subtitles});
    for (const auto& [name, e] : extras) generated.push_back({e.generate(features, rec.subtitles, g), &rec.subtitles});
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EvaluationInputs inputs;
      inputs.music_beats_s = &rec.beats;
      inputs.features = &features;
      inputs.subtitles = generated[r].second ? generated[r].second : &rec.subtitles;
      EvaluationOptions options;
      options.references = r == 0;  // the GT's own values once per clip
      rows[r].pairs.push_back(evaluate_pair(*head, gt, generated[r].first, inputs, options));
      rows[r].generated->add(generated[r].first);
    }
    progress(static_cast<std::int64_t>(c + 1), static_cast<std::int64_t>(clips.size()), clips[c]);
  }

  std::vector<EvaluationRow> out;
  nlohmann::json report = {{"data", q.data_dir.string()}, {"split", q.split}, {"clips", clips},
                           {"model", bundle.model.string()}, {"seed", q.seed}, {"rows", nlohmann::json::array()}};
  for (auto& r : rows) {
    EvaluationRow row{r.name, r.parameters, summarize(r.pairs, motion_fid(gt_moments, *r.generated))};
    if (!out.empty()) {  // the references were computed with the first row
      row.summary.gt_ba = out.front().summary.gt_ba;
      row.summary.gt_lip_sync = out.front().summary.gt_lip_sync;
      row.summary.gt_adherence = out.front().summary.gt_adherence;
    }
    report["rows"].push_back({{"name", row.name}, {"parameters", row.parameters},
                              {"metrics", nlohmann::json::parse(metric_summary_json(row.summary))}});
    out.push_back(std::move(row));
  }
  fs::create_directories(q.output_dir);
  write_file_atomic(q.output_dir / "metrics.json", report.dump(2) + "\n");
  write_file_atomic(q.output_dir / "metrics.md",
                    metrics_markdown(out, fmt::format("Evaluation on {} ({} split, {} clips)", q.data_dir.string(),
                                                      q.split, clips.size())));
  return out;
}

}  // namespace t2s
