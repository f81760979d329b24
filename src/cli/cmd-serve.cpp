// think2sing serve: the browser studio (watch, edit motion subtitles, regenerate).
#include "commands.h"
#include "options.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/server/studio-server.h"

namespace t2s::cli {
namespace {
struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8417;
  std::string workspace = "think2sing-workspace";
  std::string token;
  int max_jobs = 1;
  int max_queued = 8;
  int max_upload_mb = 200;
  std::string model;
  std::string device = "auto";
};

void run_serve_command(const ServeOptions& o) {
  ServerOptions s;
  s.host = o.host;
  s.port = o.port;
  s.token = o.token;
  s.max_upload_bytes = static_cast<std::size_t>(o.max_upload_mb) << 20;
  s.web = find_web_root();
  s.studio.workspace = o.workspace;
  s.studio.model = o.model;
  s.studio.device = o.device;
  s.studio.max_jobs = o.max_jobs;
  s.studio.max_queued = o.max_queued;
  StudioServer server(s);
  if (!s.web) log_warn("the studio page is not built (no index.html in $THINK2SING_WEB, <binary>/../web or <binary>/../share/think2sing/web); the JSON API works");
  // The URL line is what scripts and tests wait for (with --port 0 it names the chosen port).
  log_info("think2sing studio: {}{} (workspace {})", server.url(), o.token.empty() ? "" : "?token=…", o.workspace);
  if (!server.run()) throw UserError("the studio's listener stopped unexpectedly");
}
}  // namespace

void add_serve_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<ServeOptions>();
  auto* cmd = root.add_subcommand("serve", "Local web studio with a JSON API (docs/SERVER.md)");
  cmd->add_option("--host", o->host, "Address to bind; anything but loopback requires --token");
  cmd->add_option("--port", o->port, "TCP port; 0 = any free port (printed)")->check(CLI::Range(0, 65535));
  cmd->add_option("--workspace", o->workspace, "Directory for uploads, jobs and results")->envname("THINK2SING_WORKSPACE");
  cmd->add_option("--token", o->token, "Access token required on every request")->envname("THINK2SING_TOKEN");
  cmd->add_option("--max-jobs", o->max_jobs, "Jobs running at once; more are queued")->check(CLI::Range(1, 64));
  cmd->add_option("--max-queued", o->max_queued, "Jobs waiting at most; more are refused with 503")->check(CLI::Range(0, 1024));
  cmd->add_option("--max-upload-mb", o->max_upload_mb, "Largest accepted upload, MB")->check(CLI::Range(1, 10000));
  add_model_option(cmd, &o->model);
  add_device_option(cmd, &o->device);
  registry.add(cmd, [o] { run_serve_command(*o); });
}

}  // namespace t2s::cli
