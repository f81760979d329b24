// think2sing index build: the AGRA retrieval index (SQLite FTS5 + acoustic levels).
#include <fmt/format.h>

#include "commands.h"
#include "options.h"
#include "think2sing/core/log.h"
#include "think2sing/retrieval/agra-index.h"

namespace t2s::cli {
namespace {
struct IndexOptions {
  std::string data;
  std::string output;
};
}  // namespace

void add_index_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<IndexOptions>();
  auto* cmd = root.add_subcommand("index", "AGRA retrieval index over annotated lines");
  cmd->require_subcommand(1);
  auto* build = cmd->add_subcommand("build", "Build the retrieval index from a dataset");
  build->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_output_option(build, &o->output, "index file (default: DATA/agra.sqlite)", false);
  registry.add(build, [o] {
    const std::filesystem::path target = o->output.empty() ? std::filesystem::path(o->data) / "agra.sqlite" : std::filesystem::path(o->output);
    const std::size_t lines = build_agra_index(o->data, target);
    log_info("AGRA index: {} training lines -> {}", lines, target.string());
    fmt::print("{}\n", target.string());
  });
}

}  // namespace t2s::cli
