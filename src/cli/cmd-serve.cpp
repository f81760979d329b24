// think2sing serve: the browser studio (watch, edit motion subtitles, regenerate).
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8417;
  std::string workspace = "think2sing-workspace";
  std::string token;
  int max_jobs = 1;
  int max_upload_mb = 200;
  std::string model;
};
}  // namespace

void add_serve_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<ServeOptions>();
  auto* cmd = root.add_subcommand("serve", "Local web studio with a JSON API");
  cmd->add_option("--host", o->host, "Address to bind; anything but loopback requires --token");
  cmd->add_option("--port", o->port, "TCP port")->check(CLI::Range(1, 65535));
  cmd->add_option("--workspace", o->workspace, "Directory for uploads, jobs and results")->envname("THINK2SING_WORKSPACE");
  cmd->add_option("--token", o->token, "Access token required on every request")->envname("THINK2SING_TOKEN");
  cmd->add_option("--max-jobs", o->max_jobs, "Jobs running at once; more are queued")->check(CLI::Range(1, 64));
  cmd->add_option("--max-upload-mb", o->max_upload_mb, "Largest accepted upload, MB")->check(CLI::Range(1, 10000));
  add_model_option(cmd, &o->model);
  registry.add(cmd, [o] { not_built("serve"); });
}

}  // namespace t2s::cli
