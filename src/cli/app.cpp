#include <cstdio>
#include <new>

#include "commands.h"
#include "options.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/runtime/build-info.h"

namespace t2s::cli {

bool CommandRegistry::run_selected(CLI::App& root) const {
  CLI::App* current = &root;
  for (;;) {
    auto selected = current->get_subcommands();
    if (selected.empty()) break;
    current = selected.front();
  }
  auto it = runners_.find(current);
  if (it == runners_.end()) return false;
  it->second();
  return true;
}

void not_built(const std::string& command) { throw NotImplementedError("'think2sing " + command + "'"); }

std::unique_ptr<Program> make_program() {
  auto program = std::make_unique<Program>();
  auto app = std::make_unique<CLI::App>(
      "think2sing: singing audio (+ lyrics) -> motion subtitles -> expressive 3D head animation", "think2sing");
  app->option_defaults()->always_capture_default();
  app->require_subcommand(1);
  app->fallthrough();
  auto& ui = ui_settings();
  app->add_flag("-q,--quiet", ui.quiet, "Only errors on stderr: no progress bars, no info messages");
  app->add_flag("-v,--verbose", ui.verbose, "Debug messages on stderr");
  app->add_option("--threads", ui.threads, "Worker threads for compute (0 = all cores)")
      ->envname("THINK2SING_THREADS")
      ->check(CLI::Range(0, 1024));
  app->set_version_flag("--version", [] { return std::string("think2sing ") + THINK2SING_VERSION + "\n" + build_info(); },
                        "Print the version and the compute backend (libtorch, BLAS) and exit");

  auto& r = program->registry;
  add_analyze_command(*app, r);
  add_annotate_command(*app, r);
  add_synth_command(*app, r);
  add_dataset_command(*app, r);
  add_index_command(*app, r);
  add_subtitles_command(*app, r);
  add_train_command(*app, r);
  add_train_voice_command(*app, r);
  add_animate_command(*app, r);
  add_render_command(*app, r);
  add_export_command(*app, r);
  add_eval_command(*app, r);
  add_serve_command(*app, r);
  add_bench_command(*app, r);
  add_lips_command(*app, r);
  program->app = std::move(app);
  return program;
}

int run_program(int argc, const char* const* argv) {
  std::unique_ptr<Program> program;
  try {
    program = make_program();
    program->app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return program->app->exit(e);  // --help, --version
    std::fprintf(stderr, "error: %s\n", e.what());
    std::fprintf(stderr, "run 'think2sing --help' or 'think2sing <command> --help' for usage\n");
    return kExitUserError;
  }
  const auto& ui = ui_settings();
  set_log_level(ui.quiet ? LogLevel::kQuiet : ui.verbose ? LogLevel::kDebug : LogLevel::kInfo);
  set_compute_threads(ui.threads);
  set_parallel_workers(ui.threads);
  try {
    if (!program->registry.run_selected(*program->app)) {
      std::fprintf(stderr, "%s", program->app->help().c_str());
      return kExitUserError;
    }
    return 0;
  } catch (const Error& e) {
    clear_status_line();
    if (e.exit_code() == kExitUserError) {
      std::fprintf(stderr, "error: %s\n", e.what());
    } else {
      std::fprintf(stderr, "error: internal: %s\n", e.what());
    }
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    clear_status_line();
    std::fprintf(stderr, "error: internal: out of memory\n");
    return kExitInternalError;
  } catch (const std::exception& e) {
    clear_status_line();
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return kExitInternalError;
  }
}

}  // namespace t2s::cli
