// think2sing eval: the paper's metrics, baselines and tables.
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct EvalOptions {
  std::string data;
  std::string model;
  std::string baselines = "none";
  std::string split = "test";
  LlmOptions llm;
  std::string output;
  std::uint64_t seed = 0;
};
}  // namespace

void add_eval_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = root.add_subcommand("eval", "LVE, FVE, Freeze Rate, FID, SND, FDD, BA and more on a dataset split");
  cmd->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_model_option(cmd, &o->model);
  cmd->add_option("--baselines", o->baselines, "Baselines to evaluate too: none, all, or a comma list");
  cmd->add_option("--split", o->split, "Dataset split")->check(CLI::IsMember({"train", "test"}));
  add_llm_options(cmd, &o->llm);
  add_seed_option(cmd, &o->seed);
  add_output_option(cmd, &o->output, "report directory (metrics.json, metrics.md, index.html)");
  registry.add(cmd, [o] { not_built("eval"); });
}

}  // namespace t2s::cli
