// think2sing bench: speed and memory figures on this machine (not pass/fail).
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct BenchOptions {
  std::string what = "all";
  double seconds = 60.0;
  std::string model;
  std::string output;
};
}  // namespace

void add_bench_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = root.add_subcommand("bench", "Benchmarks: analysis, generator, animate, renderer, memory");
  cmd->add_option("--what", o->what, "Which benchmark")
      ->check(CLI::IsMember({"all", "analyze", "annotate", "subtitles", "generator", "animate", "render", "memory"}));
  cmd->add_option("--duration", o->seconds, "Length of the synthetic test song, seconds")->check(CLI::Range(1.0, 7200.0));
  add_model_option(cmd, &o->model);
  add_output_option(cmd, &o->output, "JSON file with the figures", false);
  registry.add(cmd, [o] { not_built("bench"); });
}

}  // namespace t2s::cli
