#pragma once
// The subcommands of `think2sing`, one file each (cmd-<name>.cpp).
// Each add_*_command declares its options on a new subcommand of `root` and registers
// the function that runs it.
#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace t2s::cli {

// Maps each (sub)subcommand to the function that runs it once parsing is complete.
class CommandRegistry {
 public:
  void add(CLI::App* command, std::function<void()> run) { runners_[command] = std::move(run); }
  // Runs the deepest selected subcommand; returns false if none has a runner.
  bool run_selected(CLI::App& root) const;

 private:
  std::map<const CLI::App*, std::function<void()>> runners_;
};

void add_analyze_command(CLI::App& root, CommandRegistry& registry);
void add_annotate_command(CLI::App& root, CommandRegistry& registry);
void add_synth_command(CLI::App& root, CommandRegistry& registry);
void add_dataset_command(CLI::App& root, CommandRegistry& registry);
void add_index_command(CLI::App& root, CommandRegistry& registry);
void add_subtitles_command(CLI::App& root, CommandRegistry& registry);
void add_train_command(CLI::App& root, CommandRegistry& registry);
void add_animate_command(CLI::App& root, CommandRegistry& registry);
void add_render_command(CLI::App& root, CommandRegistry& registry);
void add_export_command(CLI::App& root, CommandRegistry& registry);
void add_eval_command(CLI::App& root, CommandRegistry& registry);
void add_serve_command(CLI::App& root, CommandRegistry& registry);
void add_bench_command(CLI::App& root, CommandRegistry& registry);
void add_lips_command(CLI::App& root, CommandRegistry& registry);
void add_train_voice_command(CLI::App& root, CommandRegistry& registry);

// Throws NotImplementedError for a declared capability that is not built yet (exit 2).
[[noreturn]] void not_built(const std::string& command);

// The whole program's command line: root options plus every subcommand.
struct Program {
  std::unique_ptr<CLI::App> app;
  CommandRegistry registry;
};
std::unique_ptr<Program> make_program();

// Runs the program; returns the process exit code (0, 1 internal error, 2 user error).
int run_program(int argc, const char* const* argv);

}  // namespace t2s::cli
