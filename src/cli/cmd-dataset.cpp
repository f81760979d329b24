// think2sing dataset build|merge|stats|import: the training dataset and its index.
#include <cstdio>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/dataset/dataset-builder.h"
#include "think2sing/dataset/dataset-stats.h"
#include "think2sing/dataset/importers.h"

namespace t2s::cli {
namespace {
struct DatasetOptions {
  std::string corpus;
  std::string data;
  std::vector<std::string> shards;
  std::string shard;  // "i/n"
  std::string format;
  std::string source;
  std::string head = "t2s-head-v1";
  std::string output;
  std::uint64_t seed = 0;
  std::string features_from = "vocal";
  double fps = 30.0;
};

void run_build(const DatasetOptions& o) {
  DatasetBuildOptions b;
  b.corpus = o.corpus;
  b.output = o.output;
  if (!o.shard.empty()) parse_shard(o.shard, &b.shard_index, &b.shard_count);
  b.head = o.head == "t2s-head-v1" ? "" : o.head;
  b.split_seed = o.seed;
  b.features_from = o.features_from;
  b.threads = worker_threads();
  ProgressBar bar("dataset build", "clips");
  auto s = build_dataset(b, bar.progress());
  bar.finish();
  log_info("dataset {}: {} clips processed, {} already done, {} failed; {} clips in the index", o.output, s.processed, s.skipped,
           s.failed.size(), s.total_clips);
  if (s.total_clips == 0) throw UserError("no clip of '" + o.corpus + "' could be processed");
}

void run_merge(const DatasetOptions& o) {
  std::vector<std::filesystem::path> shards(o.shards.begin(), o.shards.end());
  auto s = merge_datasets(shards, o.output, o.seed);
  log_info("merged {} shards into {}: {} clips copied, {} already present, {} clips in the index", shards.size(), o.output,
           s.processed, s.skipped, s.total_clips);
}

void run_import(const DatasetOptions& o) {
  ImportOptions i;
  i.format = o.format;
  i.source = o.source;
  i.output = o.output;
  i.fps = o.fps;
  auto s = import_corpus(i);
  log_info("imported {} clips into {} ({} failed)", s.imported, o.output, s.failed.size());
  if (s.imported == 0) throw UserError("no clip of '" + o.source + "' could be imported");
}

void run_stats(const DatasetOptions& o) {
  auto stats = compute_dataset_stats(o.data);
  if (!o.output.empty()) {
    write_dataset_stats(stats, o.output);
    log_info("wrote {}/stats.md, stats.json, subtitles.svg, displacement.svg", o.output);
  }
  std::fputs(dataset_stats_markdown(stats).c_str(), stdout);
}
}  // namespace

void add_dataset_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<DatasetOptions>();
  auto* cmd = root.add_subcommand("dataset", "Build, merge, inspect and import training datasets");
  cmd->require_subcommand(1);

  auto* build = cmd->add_subcommand("build", "Corpus -> dataset: analysis, annotation, descriptors, intensities, index.sqlite");
  build->add_option("corpus", o->corpus, "Corpus directory (from 'think2sing synth' or 'dataset import')")
      ->required()
      ->check(CLI::ExistingDirectory);
  build->add_option("--shard", o->shard, "Process only shard i of n (\"i/n\", 0-based) for cluster job arrays");
  build->add_option("--features-from", o->features_from, "The model's audio features from the clean vocal stem, the mix, or the vocal estimate of the mix (`separated`, as "
                 "--separate-vocals gives at inference); lines and subtitles are always the vocal's")
      ->check(CLI::IsMember({"vocal", "mix", "separated"}))
      ->capture_default_str();
  add_head_option(build, &o->head);
  add_seed_option(build, &o->seed);
  add_output_option(build, &o->output, "dataset directory");
  registry.add(build, [o] { run_build(*o); });

  auto* merge = cmd->add_subcommand("merge", "Join dataset shards into one index");
  merge->add_option("shards", o->shards, "Shard dataset directories")->required()->check(CLI::ExistingDirectory);
  add_output_option(merge, &o->output, "dataset directory");
  add_seed_option(merge, &o->seed);
  registry.add(merge, [o] { run_merge(*o); });

  auto* stats = cmd->add_subcommand("stats", "Hours, singers, silence rate, subtitle counts, displacement statistics, plots");
  stats->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_output_option(stats, &o->output, "report directory (stats.json, stats.md, plots)", false);
  registry.add(stats, [o] { run_stats(*o); });

  auto* import = cmd->add_subcommand("import", "Import real data (EMOCA, DiffPoseTalk, SMPL-X/FLAME npz, generic folders)");
  import->add_option("--format", o->format, "Source format")
      ->required()
      ->check(CLI::IsMember({"emoca", "diffposetalk", "smplx", "generic"}));
  import->add_option("source", o->source, "Source directory")->required()->check(CLI::ExistingDirectory);
  add_head_option(import, &o->head);
  add_output_option(import, &o->output, "corpus directory");
  add_fps_option(import, &o->fps);
  registry.add(import, [o] { run_import(*o); });
}

}  // namespace t2s::cli
