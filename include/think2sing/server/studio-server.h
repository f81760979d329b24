#pragma once
// `think2sing serve`: the browser studio's HTTP server (cpp-httplib). Serves the JSON API of
// docs/SERVER.md, the song's server-sent events and, when it is built, the page (web/).
//
// Security: loopback by default; other addresses need a token (access-policy.h); request paths
// reach only what workspace.h allows; uploads are size-limited and their type is sniffed
// (upload-sniffer.h); at most max_jobs runs at once and max_queued waiting (503 beyond).
//
// Thread-safety: stop() may be called from any thread; the rest from the owning thread.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "think2sing/server/song-store.h"

namespace t2s {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8417;                              // 0 = any free port (see StudioServer::port)
  std::string token;                            // empty = none (loopback only)
  std::size_t max_upload_bytes = 200u << 20;    // audio upload limit
  std::optional<std::filesystem::path> web;     // the built page; nullopt = API only
  StudioOptions studio;
};

class StudioServer {
 public:
  // Opens the workspace and binds the port. Throws UserError for a non-loopback host without a
  // token, or when the address cannot be bound (port in use).
  explicit StudioServer(ServerOptions options);
  ~StudioServer();
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  int port() const;
  // "http://HOST:PORT/".
  std::string url() const;
  // Serves until stop(). Returns false when the listener failed.
  bool run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The built page: $THINK2SING_WEB, then <binary>/../web (a build tree), then
// <binary>/../share/think2sing/web (installed); the first folder with an index.html.
std::optional<std::filesystem::path> find_web_root();
std::vector<std::filesystem::path> web_search_path();

}  // namespace t2s
