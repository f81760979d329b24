// think2sing dataset build|merge|stats|import: the training dataset and its index.
#include "commands.h"
#include "options.h"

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
};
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
  add_head_option(build, &o->head);
  add_seed_option(build, &o->seed);
  add_output_option(build, &o->output, "dataset directory");
  registry.add(build, [o] { not_built("dataset build"); });

  auto* merge = cmd->add_subcommand("merge", "Join dataset shards into one index");
  merge->add_option("shards", o->shards, "Shard dataset directories")->required()->check(CLI::ExistingDirectory);
  add_output_option(merge, &o->output, "dataset directory");
  registry.add(merge, [o] { not_built("dataset merge"); });

  auto* stats = cmd->add_subcommand("stats", "Hours, singers, silence rate, subtitle counts, displacement statistics, plots");
  stats->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_output_option(stats, &o->output, "report directory (stats.json, stats.md, plots)", false);
  registry.add(stats, [o] { not_built("dataset stats"); });

  auto* import = cmd->add_subcommand("import", "Import real data (EMOCA, DiffPoseTalk, SMPL-X/FLAME npz, generic folders)");
  import->add_option("--format", o->format, "Source format")
      ->required()
      ->check(CLI::IsMember({"emoca", "diffposetalk", "smplx", "generic"}));
  import->add_option("source", o->source, "Source directory")->required()->check(CLI::ExistingDirectory);
  add_head_option(import, &o->head);
  add_output_option(import, &o->output, "corpus directory");
  registry.add(import, [o] { not_built("dataset import"); });
}

}  // namespace t2s::cli
