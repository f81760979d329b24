#include "think2sing/pipeline/evaluation-job.h"

#include "evaluation-report.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/core/parallel.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-builder.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/text-file.h"
#include "think2sing/model/generator.h"
#include "think2sing/model/model-bundle.h"
#include "think2sing/pipeline/song-inputs.h"
#include "think2sing/reasoning/llm-reasoner.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/retrieval/agra-index.h"
#include "think2sing/runtime/build-info.h"
#include "think2sing/train/training-data.h"

namespace t2s {
namespace fs = std::filesystem;


namespace {

// The song a clip's features were made from, as a user would give it to `animate` (the dataset
// builder's own choice, ClipRecord::features_from); none when the record predates it or the corpus
// clip's audio is gone.
std::optional<SongSource> clip_song_source(const ClipRecord& rec) {
  if (rec.features_from.empty()) return std::nullopt;
  const fs::path dir(rec.source_dir);
  const fs::path voice = clip_audio_file(dir), mix = dir / "mix.wav";
  if (voice.empty()) {
    log_warn("eval: clip '{}': no audio in {} any more; its stored features are used", rec.name, dir.string());
    return std::nullopt;
  }
  SongSource song;
  song.lyrics = clip_lyrics_file(dir);
  const bool has_mix = fs::exists(mix) && voice != mix;
  song.audio = has_mix ? mix : voice;
  song.separate_vocals = rec.features_from == "separated";
  if (rec.features_from == "vocal" && has_mix) song.vocals = voice;  // animate MIX --vocals VOICE
  return song;
}

// The phones a synthetic clip sings (synth's meta.json "phones": [start, end, IPA, ...]); empty
// for a clip without them.
std::vector<LabelledPhone> corpus_phones(const std::string& source_dir) {
  std::vector<LabelledPhone> out;
  const fs::path meta_path = fs::path(source_dir) / "meta.json";
  if (!fs::exists(meta_path)) return out;
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(read_text_file(meta_path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta_path.string(), std::string("not valid JSON: ") + e.what());
  }
  if (!meta.is_object() || !meta.contains("phones")) return out;
  for (const auto& p : meta["phones"]) {
    if (!p.is_array() || p.size() < 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_string())
      throw InputError(meta_path.string(), "a phone must be [start, end, phone, ...]");
    out.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<std::string>()});
  }
  return out;
}

struct Row {
  std::string name;
  std::int64_t parameters = 0;
  std::vector<MetricSet> pairs;
  std::unique_ptr<MotionFeatureMoments> generated;
};

std::string baseline_row_name(const std::string& variant) {
  return variant == "regression" ? "regression baseline (FaceFormer-style)" : "Think2Sing " + variant;
}

// How a checkpoint is conditioned in the table (as it was trained).
std::string conditioning_name(const ModelConfig& c) {
  if (!c.uses_subtitles()) return "";
  return c.variant == ModelVariant::kLyricsSub ? ", lyric lines" : ", GT subtitles";
}

}  // namespace

std::vector<EvaluationRow> run_evaluation(const EvaluationRequest& q, const Progress& progress) {
  const ModelBundle bundle = resolve_model(q.model);
  const Generator generator = Generator::load(bundle.model);
  if (bundle.index.empty()) throw UserError("eval: the model '" + bundle.model.string() + "' has no AGRA index beside it");
  const AgraIndex index(bundle.index);
  std::vector<std::pair<std::string, Generator>> extras;
  nlohmann::json missing = nlohmann::json::array();
  if (q.baselines) {
    for (const std::string& variant : kBaselineVariants) {
      auto it = std::find_if(bundle.baselines.begin(), bundle.baselines.end(), [&](const auto& b) { return b.first == variant; });
      if (it != bundle.baselines.end()) {
        extras.emplace_back(baseline_row_name(variant), Generator::load(it->second));
      } else {
        missing.push_back(variant);
        log_warn("eval: no '{}' baseline beside the model (train one on the same split with `think2sing train DATA --variant {} "
                 "--release {}-{}.t2s`)",
                 variant, variant, (bundle.model.parent_path() / bundle.model.stem()).string(), variant);
      }
    }
  }
  for (const auto& [name, path] : q.extra_models) extras.emplace_back(name, Generator::load(path));
  const auto head = load_head_model(generator.head_model());
  std::vector<std::string> clips = dataset_clips(q.data_dir, q.split);
  if (q.max_clips > 0 && clips.size() > static_cast<std::size_t>(q.max_clips)) clips.resize(static_cast<std::size_t>(q.max_clips));
  if (clips.empty()) throw UserError("eval: dataset '" + q.data_dir.string() + "' has no " + q.split + " clips");

  const std::size_t E = head->num_expressions();
  std::vector<Row> rows;
  auto add_row = [&](std::string name, std::int64_t params) {
    rows.push_back({std::move(name), params, {}, std::make_unique<MotionFeatureMoments>(E)});
  };
  add_row("mean GT (static)", 0);
  add_row("Think2Sing, GT subtitles", generator.parameters());
  if (!q.gt_rows_only) add_row("Think2Sing, Sing-CoT subtitles (offline)", generator.parameters());
  if (q.llm && !q.gt_rows_only) add_row("Think2Sing, Sing-CoT subtitles (LLM " + q.llm->model + ")", generator.parameters());
  for (const auto& [name, g] : extras) add_row(name + conditioning_name(g.config()), g.parameters());
  if (q.oracle) {
    if (!generator.config().uses_intensity())
      throw UserError("eval --oracle: the model '" + bundle.model.string() + "' has no Intensity2Motion (variant " +
                      variant_name(generator.config().variant) + ")");
    // a diagnostic, not a model: no parameter count in the table
    if (generator.config().arch >= 2) {  // a fixed scale: no window range to know or not
      add_row("Intensity2Motion on GT intensities, fixed scale (oracle)", 0);
    } else {
      add_row("Intensity2Motion on GT intensities, window min/max (oracle)", 0);
      add_row("Intensity2Motion on GT intensities, train mean min/max (oracle)", 0);
    }
  }

  // Clips are evaluated in parallel (`q.threads` workers, each with its own reasoners and index
  // connection; the generators are shared, read-only), and their results are folded in clip order,
  // so the report does not depend on the number of workers.
  struct ClipResult {
    std::vector<MetricSet> pairs;                // one per row
    std::vector<MotionFeatureMoments> moments;   // one per row
    std::unique_ptr<MotionFeatureMoments> gt;
    bool llm_fell_back = false;
    int passed_round = 0;  // of the offline Sing-CoT run (0: no round passed, or not run)
    bool as_animate = false;  // analysed and generated as `animate` does (else stored features only)
  };
  struct FirstClip {
    std::string name;
    MotionSequence gt, generated;
    FrameFeatures features;
    std::vector<MotionSubtitle> subtitles;
    std::vector<double> beats;
  } first;
  GenerateOptions generate;
  generate.seed = q.seed;
  generate.guidance = q.guidance;
  generate.region_guidance = q.region_guidance;
  generate.jaw_follows_voice = q.jaw_follows_voice;
  auto evaluate_clip = [&](std::size_t c, const AgraIndex& idx, SingCotBackend& offline, SingCotBackend* llm) {
    const fs::path dir = q.data_dir / "clips" / clips[c];
    const ClipRecord rec = read_clip_record(dir / "record.json");
    const MotionSequence gt = read_motion(dir / "motion.npz");
    if (gt.head_model != generator.head_model())
      throw UserError("eval: clip '" + clips[c] + "' is on head '" + gt.head_model + "', the model on '" +
                      generator.head_model() + "'");
    ClipResult result;
    // The song as `animate` analyses and generates it (its beats, the voice's features for the jaw
    // stage, the lyrics' phonemes for the mouth); a dataset built before features_from was recorded,
    // or whose corpus has moved: its stored features and beats only.
    std::shared_ptr<const Analysis> analysis;
    ArticulationInput articulation;
    GenerateOptions g = generate;
    if (const auto song = clip_song_source(rec)) {
      if (q.analyses) {
        std::lock_guard lock(q.analyses->mutex);
        if (auto it = q.analyses->by_clip.find(rec.name); it != q.analyses->by_clip.end()) analysis = it->second;
      }
      if (!analysis) {
        analysis = std::make_shared<const Analysis>(analyze_audio(song->audio, song_analysis_options(*song, generate, idx.thresholds())));
        if (q.analyses) {
          std::lock_guard lock(q.analyses->mutex);
          q.analyses->by_clip[rec.name] = analysis;
        }
      }
      articulation = articulation_input(*analysis);
      g = song_generate_options(*analysis, generate, q.articulate ? &articulation : nullptr);
      result.as_animate = true;
    } else {
      g.beats = rec.beats;
    }
    const FrameFeatures stored = analysis ? FrameFeatures{} : read_frame_features(dir / "features.t2sf");
    const FrameFeatures& features = analysis ? analysis->frames : stored;
    const std::vector<LabelledPhone> sung_phones = corpus_phones(rec.source_dir);
    result.gt = std::make_unique<MotionFeatureMoments>(E);
    result.gt->add(gt);
    SingCotOptions cot;
    cot.rounds = q.rounds;
    SingCotResult reasoned;
    if (!q.gt_rows_only) reasoned = run_sing_cot(clip_query(rec, idx.thresholds()), &idx, offline, cot);
    result.passed_round = reasoned.passed_round;

    std::vector<std::pair<MotionSequence, const std::vector<MotionSubtitle>*>> generated;
    generated.push_back({mean_gt_sequence(gt), nullptr});
    generated.push_back({generator.generate(features, rec.subtitles, g), &rec.subtitles});
    if (!q.gt_rows_only) generated.push_back({generator.generate(features, reasoned.subtitles, g), &reasoned.subtitles});
    SingCotResult llm_reasoned;
    if (llm && !q.gt_rows_only) {
      llm_reasoned = run_sing_cot(clip_query(rec, idx.thresholds()), &idx, *llm, cot);
      result.llm_fell_back = llm_reasoned.backend != llm->name();
      generated.push_back({generator.generate(features, llm_reasoned.subtitles, g), &llm_reasoned.subtitles});
    }
    const std::vector<MotionSubtitle> lyric_subtitles = lyric_line_subtitles(rec);
    for (const auto& [name, e] : extras) {
      const auto& conditioning = e.config().variant == ModelVariant::kLyricsSub ? lyric_subtitles : rec.subtitles;
      generated.push_back({e.generate(features, conditioning, g), &rec.subtitles});
    }
    if (q.oracle) {
      const std::vector<float> proxy = read_clip_proxy(dir, generator.config().arch);
      std::vector<IntensityRange> ranges = {IntensityRange::kWindow};
      if (generator.config().arch < 2) ranges.push_back(IntensityRange::kTrainMean);
      for (IntensityRange range : ranges) {
        MotionSequence m = generator.map_intensities(proxy, gt.fps, range);
        std::copy_n(gt.neck_pose.begin(), std::min(gt.neck_pose.size(), m.neck_pose.size()), m.neck_pose.begin());
        GenerateOptions finish = g;
        finish.report = nullptr;
        generator.finish_motion(m, features, finish);  // the generated rows' jaw stage, articulation and range
        generated.push_back({std::move(m), &rec.subtitles});
      }
    }
    if (c == 0) first = {clips[c], gt, generated[1].first, features, rec.subtitles, rec.beats};
    if (q.write_motion) {
      const fs::path out = q.output_dir / "motion" / clips[c];
      fs::create_directories(out);
      for (std::size_t r = 0; r < rows.size(); ++r) write_motion(out / (row_file_name(rows[r].name) + ".npz"), generated[r].first);
    }
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EvaluationInputs inputs;
      inputs.music_beats_s = &rec.beats;
      inputs.features = &features;
      inputs.subtitles = generated[r].second ? generated[r].second : &rec.subtitles;
      inputs.phones = &sung_phones;
      EvaluationOptions options;
      options.references = r == 0;  // the GT's own values once per clip
      result.pairs.push_back(evaluate_pair(*head, gt, generated[r].first, inputs, options));
      result.moments.emplace_back(E).add(generated[r].first);
    }
    return result;
  };

  // Per worker: the index's SQLite connection (worker 0, the calling thread, uses the one opened
  // above) and the reasoners (the LLM client's HTTP connection and cache) are not shared.
  struct WorkerState {
    std::optional<AgraIndex> index;
    std::unique_ptr<SingCotBackend> offline;
    std::unique_ptr<LlmClient> client;
    std::unique_ptr<SingCotBackend> llm;  // uses `client`, so declared after it
  };
  const int workers = resolve_worker_count(q.threads);
  std::vector<WorkerState> states(static_cast<std::size_t>(workers));
  std::vector<std::optional<ClipResult>> results(clips.size());
  std::atomic<std::size_t> done{0};
  // The workers share the caller's intra-op threads: W workers each running all of them would
  // oversubscribe the cores, and OpenMP's spinning teams then slow every worker down.
  const RestoreComputeThreads restore;
  const std::size_t running = std::min<std::size_t>(static_cast<std::size_t>(workers), clips.size());
  const int share = std::max(1, restore.threads() / static_cast<int>(std::max<std::size_t>(running, 1)));
  parallel_for(clips.size(), workers, [&](std::size_t c, int worker) {
    WorkerState& s = states[static_cast<std::size_t>(worker)];
    if (!s.offline) {
      if (running > 1) set_compute_threads(share);
      if (worker != 0) s.index.emplace(bundle.index);
      s.offline = make_offline_reasoner();
      if (q.llm) {
        s.client = std::make_unique<LlmClient>(*q.llm);
        s.llm = make_llm_reasoner(*s.client);
      }
    }
    results[c] = evaluate_clip(c, worker == 0 ? index : *s.index, *s.offline, s.llm.get());
    const std::size_t d = ++done;
    if (worker == 0) progress(static_cast<std::int64_t>(d), static_cast<std::int64_t>(clips.size()), clips[c]);
  });
  states.clear();
  progress(static_cast<std::int64_t>(clips.size()), static_cast<std::int64_t>(clips.size()), "done");

  MotionFeatureMoments gt_moments(E);
  int llm_fallbacks = 0, clips_as_animate = 0;
  std::vector<int> passed_by(static_cast<std::size_t>(q.rounds) + 1, 0);  // [k]: clips whose Sing-CoT passed within k rounds
  for (auto& result : results) {
    gt_moments.merge(*result->gt);
    llm_fallbacks += result->llm_fell_back;
    clips_as_animate += result->as_animate;
    for (int k = std::max(1, result->passed_round); result->passed_round > 0 && k <= q.rounds; ++k) ++passed_by[static_cast<std::size_t>(k)];
    for (std::size_t r = 0; r < rows.size(); ++r) {
      rows[r].pairs.push_back(std::move(result->pairs[r]));
      rows[r].generated->merge(result->moments[r]);
    }
    result.reset();
  }

  std::vector<EvaluationRow> out;
  nlohmann::json report = {{"data", q.data_dir.string()}, {"split", q.split}, {"clips", clips},
                           {"model", bundle.model.string()}, {"seed", q.seed}, {"guidance", q.guidance},
                           {"region_guidance", {generate.region_weight(0), generate.region_weight(1), generate.region_weight(2), generate.region_weight(3)}},
                           {"jaw_follows_voice", generate.jaw_follows_voice},
                           {"articulate", q.articulate},
                           {"clips_as_animate", clips_as_animate},
                           {"rows", nlohmann::json::array()},
                           {"missing_baselines", missing}};
  if (q.llm) report["llm"] = {{"url", q.llm->url}, {"model", q.llm->model}, {"offline_fallbacks", llm_fallbacks}};
  if (!q.gt_rows_only) {
    // The offline Sing-CoT's validation: the share of clips passed within 1..rounds rounds (pass@k).
    nlohmann::json pass = nlohmann::json::object();
    for (int k = 1; k <= q.rounds; ++k)
      pass[std::to_string(k)] = clips.empty() ? 0.0 : static_cast<double>(passed_by[static_cast<std::size_t>(k)]) / static_cast<double>(clips.size());
    report["sing_cot"] = {{"rounds", q.rounds}, {"pass_at", pass}};
  }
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
  const std::string md =
      metrics_markdown(out, fmt::format("Evaluation on {} ({} split, {} clips)", q.data_dir.string(), q.split, clips.size()));
  write_file_atomic(q.output_dir / "metrics.md", md);
  write_file_atomic(q.output_dir / "index.html", report_html(out, first.name, first.gt, first.generated, first.features,
                                                             first.subtitles, first.beats, md));
  return out;
}

}  // namespace t2s
