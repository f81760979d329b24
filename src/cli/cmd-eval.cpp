// think2sing eval: the paper's metrics and comparison table on a dataset split.
#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/pipeline/evaluation-job.h"
#include "think2sing/io/text-file.h"

namespace t2s::cli {
namespace {
struct EvalOptions {
  std::string data;
  std::string model;
  std::vector<std::string> compare;
  std::string baselines = "none";
  bool oracle = false;
  std::string split = "test";
  std::string output;
  std::uint64_t seed = 0;
  std::vector<std::uint64_t> seeds;
  double guidance = GenerateOptions{}.guidance;
  bool guidance_given = false;  // --guidance: every region
  std::string region_guidance;
  bool free_jaw = false;
  bool audio_mouth = false;
  std::string rows = "all";
  int max_clips = 0;
  bool write_motion = false;
  LlmOptions llm;
};

void run_eval(const EvalOptions& o) {
  EvaluationRequest r;
  r.baselines = o.baselines == "all";
  r.oracle = o.oracle;
  r.llm = llm_config(o.llm);
  r.rounds = o.llm.rounds;
  r.data_dir = o.data;
  r.split = o.split;
  r.model = o.model;
  r.seed = o.seed;
  r.guidance = o.guidance;
  if (o.guidance_given) r.region_guidance = {-1.0, -1.0, -1.0, -1.0};
  parse_region_guidance(o.region_guidance, &r.region_guidance);
  r.jaw_follows_voice = !o.free_jaw;
  r.articulate = !o.audio_mouth;
  r.gt_rows_only = o.rows == "gt";
  r.max_clips = o.max_clips;
  r.write_motion = o.write_motion;
  r.output_dir = o.output;
  r.threads = worker_threads();
  for (const std::string& c : o.compare) {
    const auto eq = c.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == c.size())
      throw UserError("--compare '" + c + "': expected NAME=CHECKPOINT, e.g. direct-flame=run-df/checkpoint.t2s");
    r.extra_models.emplace_back(c.substr(0, eq), c.substr(eq + 1));
  }
  ProgressBar bar("eval", "clips");
  if (!o.seeds.empty()) {
    run_evaluation_seeds(r, o.seeds, bar.progress());
    bar.finish();
    log_info("wrote {}/seeds.json and seeds.md ({} seeds; each seed's report in seed-S/)", o.output, o.seeds.size());
    std::fputs(read_text_file(std::filesystem::path(o.output) / "seeds.md").c_str(), stdout);
    return;
  }
  const auto rows = run_evaluation(r, bar.progress());
  bar.finish();
  log_info("wrote {}/metrics.json, metrics.md and index.html ({} rows)", o.output, rows.size());
  std::fputs(metrics_markdown(rows, "think2sing eval").c_str(), stdout);
}
}  // namespace

void add_eval_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = root.add_subcommand("eval", "LVE, FVE, Freeze Rate, FID, SND, FDD, BA and more on a dataset split");
  cmd->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_model_option(cmd, &o->model);
  cmd->add_option("--compare", o->compare, "Also evaluate these checkpoints (NAME=CHECKPOINT, repeatable) with GT subtitles");
  cmd->add_option("--baselines", o->baselines,
                  "Baselines to evaluate too: all = the model's NAME-regression/-direct-flame/-lyrics-sub.t2s beside it "
                  "(each trained on the same split); none (mean GT is always a row)")
      ->check(CLI::IsMember({"none", "all"}));
  cmd->add_flag("--oracle", o->oracle,
                "Also the Intensity2Motion oracle rows: each clip's GT intensities through the model's mapper "
                "(with the window's true min/max, and with the train mean that inference uses), neck from the GT");
  cmd->add_option("--split", o->split, "Dataset split (all: every clip, e.g. of a corpus the model never saw)")
      ->check(CLI::IsMember({"train", "test", "all"}));
  add_seed_option(cmd, &o->seed);
  cmd->add_option("--seeds", o->seeds,
                  "Evaluate once per sampling seed (e.g. --seeds 0 1 2 3 4) and report mean ± sd over them (seeds.json, "
                  "seeds.md; each seed's report in seed-S/); replaces --seed");
  add_guidance_option(cmd, &o->guidance)->each([o](const std::string&) { o->guidance_given = true; });
  add_region_guidance_option(cmd, &o->region_guidance);
  add_free_jaw_option(cmd, &o->free_jaw);
  add_audio_mouth_option(cmd, &o->audio_mouth);
  cmd->add_option("--rows", o->rows,
                  "Rows: all, or gt = only mean GT and the model with GT subtitles (plus --baselines/--oracle), e.g. for "
                  "guidance sweeps")
      ->check(CLI::IsMember({"all", "gt"}));
  cmd->add_option("--max-clips", o->max_clips, "Only the first N clips of the split in name order (0 = all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--write-motion", o->write_motion,
                "Also write every row's motion per clip: OUTPUT/motion/CLIP/ROW.npz (e.g. to annotate or render the oracle)");
  add_llm_options(cmd, &o->llm);
  add_output_option(cmd, &o->output, "report directory (metrics.json, metrics.md, index.html)");
  registry.add(cmd, [o] { run_eval(*o); });
}

}  // namespace t2s::cli
