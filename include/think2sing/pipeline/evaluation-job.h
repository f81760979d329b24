#pragma once
// `think2sing eval`: the paper's comparison table on a dataset split. For every clip of the split
// the ground-truth motion is compared (eval/metric-set.h) with
//   mean-gt          the static mean ground-truth pose (the paper's reference row)
//   gt-subtitles     the model conditioned on the clip's annotated motion subtitles
//   sing-cot         the model conditioned on offline Sing-CoT subtitles (AGRA over the model's
//                    index; the clip's own lines are the query, discretised with the index's
//                    global thresholds as for an unseen singer)
//   sing-cot (LLM)   the same with an OpenAI-compatible LLM as the reasoner (`llm`); songs where it
//                    was unreachable fall back to the offline reasoner and are counted in metrics.json
// plus the bundle's baselines (`baselines`: the regression baseline, direct-flame, lyrics-sub, each
// trained on the same split) and any extra checkpoints (`extra_models`), each conditioned as it was
// trained: GT subtitles, the lyric lines (lyrics-sub) or nothing (regression, no-sub). With `oracle`,
// two diagnostic rows of what Intensity2Motion alone costs: the clip's own GT intensities (its
// intensity.npz) through the model's mapper, with each window's true min/max and with the train
// mean min/max that inference uses, the neck taken from the GT (Generator::map_intensities). Set-level
// FID_fm / FID_dfm / SND per row. metrics.json lists the baselines the bundle lacks.
//
// Writes metrics.json, metrics.md and index.html (bar charts per metric; for the first clip GT vs
// generated curves per region with the subtitles as bands, jaw opening vs loudness with beats), and
// with `write_motion` every row's motion per clip (to annotate or render, e.g. what the oracle draws).
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/core/progress.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/eval/metric-set.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/model/generator.h"
#include "think2sing/reasoning/llm-client.h"
#include "think2sing/reasoning/retrieval-ablation.h"  // clip_query

namespace t2s {

struct SongAnalyses;  // the clips' song analyses, kept across runs (evaluation-job.cpp)

struct EvaluationRequest {
  std::filesystem::path data_dir;
  std::string split = "test";
  std::string model;  // empty = the embedded default
  std::vector<std::pair<std::string, std::filesystem::path>> extra_models;  // (row name, checkpoint)
  bool baselines = false;  // also every baseline of the model's bundle (ModelBundle::baselines)
  bool oracle = false;     // also the Intensity2Motion oracle rows (GT intensities through the mapper)
  std::optional<LlmConfig> llm;  // also a row with Sing-CoT subtitles from this LLM (offline fallback per song)
  int rounds = SingCotOptions{}.rounds;  // Sing-CoT validation/feedback rounds (offline and LLM rows)
  std::uint64_t seed = 0;
  double guidance = GenerateOptions{}.guidance;  // classifier-free guidance of every generated row
  std::array<double, 4> region_guidance = GenerateOptions{}.region_guidance;  // per region (< 0: `guidance`)
  bool jaw_follows_voice = GenerateOptions{}.jaw_follows_voice;  // every generated row
  bool articulate = true;  // the mouth sings the lyrics' phonemes, as `animate` does (false: --audio-mouth)
  bool gt_rows_only = false;
  int max_clips = 0;           // > 0: only the first N clips of the split (name order)   // only mean GT and the model with GT subtitles (plus baselines/oracle when asked)
  std::filesystem::path output_dir;  // metrics.json, metrics.md, index.html
  bool write_motion = false;  // also output_dir/motion/CLIP/ROW.npz: every row's motion (ROW: row_file_name)
  int threads = 0;  // clips evaluated at once (0 = one per core); the report does not depend on it
  // Each clip's song analysis (it does not depend on the seed or the model), shared by the runs
  // given the same cache (run_evaluation_seeds makes one); null = analysed per run.
  std::shared_ptr<SongAnalyses> analyses;
};

struct EvaluationRow {
  std::string name;
  std::int64_t parameters = 0;  // 0 for mean-gt and the oracle rows
  MetricSummary summary;
};

// Runs every row over the split and writes the report files atomically. Progress: clips (from the
// calling thread).
std::vector<EvaluationRow> run_evaluation(const EvaluationRequest& request, const Progress& progress = {});

// A row's name as a file name: lower case, runs of anything but [a-z0-9] as one '-' ("Think2Sing, GT
// subtitles" -> "think2sing-gt-subtitles").
std::string row_file_name(const std::string& row_name);

// Sampling seeds: run_evaluation once per seed (into output_dir/seed-S/), then output_dir/seeds.json
// (per row, every numeric metric's mean, sd (n - 1) and values over the seeds) and seeds.md (the
// main columns as mean ± sd). Returns seeds.json's object. UserError for an empty list.
nlohmann::json run_evaluation_seeds(const EvaluationRequest& request, const std::vector<std::uint64_t>& seeds,
                                    const Progress& progress = {});

// The paper's column layout: | method | LVE | FVE | Freeze | FID_fm | FID_dfm | SND | FDD | BA | params | ...
std::string metrics_markdown(const std::vector<EvaluationRow>& rows, const std::string& title);

}  // namespace t2s
