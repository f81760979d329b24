#pragma once
// The studio's JSON API on an httplib::Server (private to src/server; the routes are listed in
// docs/SERVER.md). Handlers turn UserError into 400 and anything else into 500; they never let
// an exception reach httplib.
#include <atomic>
#include <cstddef>

#include <httplib.h>

#include "think2sing/server/song-store.h"

namespace t2s::server {

struct RouteContext {
  SongStore* store = nullptr;
  std::size_t max_upload_bytes = 0;
  bool page_built = false;
  bool token_required = false;
  const std::atomic<bool>* stopping = nullptr;  // ends event streams
};

// Registers every /api/ route. `ctx` must outlive the server.
void add_api_routes(httplib::Server& server, const RouteContext& ctx);

// The largest lyrics upload accepted.
inline constexpr std::size_t kMaxLyricsBytes = 1u << 20;

}  // namespace t2s::server
