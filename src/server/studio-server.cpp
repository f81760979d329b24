#include "think2sing/server/studio-server.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>

#include <fmt/format.h>
#include <httplib.h>

#include "http-responses.h"
#include "studio-routes.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/server/access-policy.h"
#include "think2sing/server/workspace.h"

namespace t2s {
namespace fs = std::filesystem;

namespace {
// Connections served at once (an open page holds one for its event stream).
constexpr int kHttpThreads = 32;
// Multipart framing and small form fields around the audio and lyrics.
constexpr std::size_t kFormOverheadBytes = 64u << 10;

// The page loads only its own scripts and talks only to this server.
constexpr const char* kPagePolicy =
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; "
    "media-src 'self' blob:; connect-src 'self' data: blob:; worker-src 'self' blob:; object-src 'none'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

constexpr const char* kNoPage = R"(<!doctype html><meta charset="utf-8"><title>think2sing studio</title>
<body style="font-family:sans-serif;max-width:40em;margin:3em auto">
<h1>think2sing studio</h1><p>The page is not built: this build had no Node.js/npm (run
<code>scripts/setup.sh</code>, then build again), or set <code>THINK2SING_WEB</code> to a built page.
The JSON API works: see <code>docs/SERVER.md</code>.</p></body>)";
}  // namespace

std::vector<fs::path> web_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("THINK2SING_WEB"); env && *env) dirs.emplace_back(env);
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    const fs::path prefix = fs::path(std::string(exe, static_cast<std::size_t>(n))).parent_path().parent_path();
    dirs.push_back(prefix / "web");
    dirs.push_back(prefix / "share" / "think2sing" / "web");
  }
  return dirs;
}

std::optional<fs::path> find_web_root() {
  for (const auto& dir : web_search_path()) {
    std::error_code ec;
    if (fs::is_regular_file(dir / "index.html", ec)) return fs::canonical(dir, ec);
  }
  return std::nullopt;
}

struct StudioServer::Impl {
  ServerOptions options;
  AccessPolicy policy;
  SongStore store;
  httplib::Server http;
  std::atomic<bool> stopping{false};
  server::RouteContext ctx;
  int port = 0;

  explicit Impl(ServerOptions o)
      : options(std::move(o)), policy(options.host, options.token), store(options.studio) {}

  void serve_static(const httplib::Request& req, httplib::Response& res) const {
    if (req.path.rfind("/api/", 0) == 0 || req.path == "/api") return server::send_error(res, 404, "no such API route: " + req.path);
    if (!options.web) {
      if (req.path == "/" || req.path == "/index.html") return res.set_content(kNoPage, "text/html; charset=utf-8");
      return server::send_error(res, 404, "the page is not built");
    }
    const std::string relative = req.path == "/" ? "index.html" : req.path.substr(1);
    const auto file = resolve_inside(*options.web, relative);
    if (!file) return server::send_error(res, 400, "bad path");
    std::error_code ec;
    if (!fs::is_regular_file(*file, ec)) return server::send_error(res, 404, "no such file: " + req.path);
    if (file->extension() == ".html") res.set_header("Content-Security-Policy", kPagePolicy);
    server::send_file(res, *file, server::mime_type_for(*file));
  }

  httplib::Server::HandlerResponse check_access(const httplib::Request& req, httplib::Response& res) const {
    AccessRequest a;
    a.host = req.get_header_value("Host");
    a.authorization = req.get_header_value("Authorization");
    a.cookie = req.get_header_value("Cookie");
    a.query_token = req.get_param_value("token");
    a.method = req.method;
    a.origin = req.get_header_value("Origin");
    a.fetch_site = req.get_header_value("Sec-Fetch-Site");
    switch (policy.check(a)) {
      case AccessVerdict::kAllowed:
        // Opening the page with ?token= lets its later requests (assets, audio, events) carry it.
        if (policy.token_required() && !a.query_token.empty()) res.set_header("Set-Cookie", policy.session_cookie());
        return httplib::Server::HandlerResponse::Unhandled;
      case AccessVerdict::kUnauthorized:
        res.set_header("WWW-Authenticate", "Bearer");
        server::send_error(res, 401, "a valid access token is required (Authorization: Bearer TOKEN, or open the page with ?token=TOKEN)");
        return httplib::Server::HandlerResponse::Handled;
      case AccessVerdict::kCrossSite:
        server::send_error(res, 403, "requests that change something must come from the studio's own page");
        return httplib::Server::HandlerResponse::Handled;
      case AccessVerdict::kForeignHost:
        server::send_error(res, 403, "the studio answers only requests addressed to a loopback host (start it with --token to serve others)");
        return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Handled;
  }
};

StudioServer::StudioServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& s = *impl_;
  auto& http = s.http;
  http.new_task_queue = [] { return new httplib::ThreadPool(kHttpThreads); };
  http.set_payload_max_length(s.options.max_upload_bytes + server::kMaxLyricsBytes + kFormOverheadBytes);
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                            {"Referrer-Policy", "no-referrer"},
                            {"X-Frame-Options", "DENY"},
                            {"Cache-Control", "no-store"}});
  http.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) { return s.check_access(req, res); });
  http.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    log_warn("{} {}: {}", req.method, req.path, what);
    server::send_error(res, 500, "internal: " + what);
  });
  // Errors httplib makes itself (413, 404 for an unknown method, ...) get the same JSON form.
  http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    server::send_error(res, res.status, res.status == 413 ? "the upload is larger than the limit (--max-upload-mb)"
                                                          : fmt::format("HTTP {}", res.status));
    return httplib::Server::HandlerResponse::Handled;
  }));
  http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    log_debug("{} {} -> {}", req.method, req.path, res.status);
  });

  s.ctx.store = &s.store;
  s.ctx.max_upload_bytes = s.options.max_upload_bytes;
  s.ctx.page_built = s.options.web.has_value();
  s.ctx.token_required = s.policy.token_required();
  s.ctx.stopping = &s.stopping;
  server::add_api_routes(http, s.ctx);
  http.Get("/(.*)", [&s](const httplib::Request& req, httplib::Response& res) { s.serve_static(req, res); });

  if (s.options.port == 0) {
    s.port = http.bind_to_any_port(s.options.host);
  } else if (http.bind_to_port(s.options.host, s.options.port)) {
    s.port = s.options.port;
  }
  if (s.port <= 0)
    throw UserError(fmt::format("cannot listen on {}:{} (is the port in use, or the address not of this machine?)",
                                s.options.host, s.options.port));
}

StudioServer::~StudioServer() { stop(); }

int StudioServer::port() const { return impl_->port; }

std::string StudioServer::url() const {
  const std::string& h = impl_->options.host;
  return fmt::format("http://{}:{}/", h.find(':') != std::string::npos ? "[" + h + "]" : h, impl_->port);
}

bool StudioServer::run() { return impl_->http.listen_after_bind(); }

void StudioServer::stop() {
  impl_->stopping = true;
  impl_->http.stop();
}

}  // namespace t2s
