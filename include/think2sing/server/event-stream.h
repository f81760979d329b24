#pragma once
// Server-sent events (the HTML "text/event-stream" format) for the studio page: a song's jobs
// publish `state` and `progress` events; every open page reads them from its EventSource.
// Events are numbered from 1; a reader asks for those after the last number it saw, so a page
// that reconnects (Last-Event-ID) misses nothing still kept (the newest kKeptEvents).
//
// Thread-safety: all members may be called from any thread.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace t2s {

struct ServerEvent {
  std::uint64_t id = 0;
  std::string type;     // "state", "progress"
  nlohmann::json data;
};

// "id: N\nevent: TYPE\ndata: JSON\n\n".
std::string format_server_event(const ServerEvent& e);

class EventStream {
 public:
  static constexpr std::size_t kKeptEvents = 512;

  // Appends an event and wakes the readers.
  void publish(const std::string& type, nlohmann::json data);

  // Events with id > `after`, waiting up to `timeout` for one; empty on timeout or close().
  std::vector<ServerEvent> wait_after(std::uint64_t after, std::chrono::milliseconds timeout);

  // Wakes every reader for good (server shutdown).
  void close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<ServerEvent> events_;
  std::uint64_t last_id_ = 0;
  bool closed_ = false;
};

}  // namespace t2s
