// think2sing: the one program. Everything is in the library; main only wires signals.
#include <csignal>

#include "commands.h"
#include "think2sing/core/atomic-file.h"

namespace {
void on_terminate_signal(int sig) {
  t2s::remove_pending_temp_files();  // a killed run leaves no partial output
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_terminate_signal);
  std::signal(SIGTERM, on_terminate_signal);
  std::signal(SIGPIPE, SIG_IGN);
  return t2s::cli::run_program(argc, argv);
}
