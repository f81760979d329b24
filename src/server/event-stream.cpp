#include "think2sing/server/event-stream.h"

namespace t2s {

std::string format_server_event(const ServerEvent& e) {
  // dump() escapes newlines, so the data is one line as the format requires.
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data.dump() + "\n\n";
}

void EventStream::publish(const std::string& type, nlohmann::json data) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back({++last_id_, type, std::move(data)});
    while (events_.size() > kKeptEvents) events_.pop_front();
  }
  changed_.notify_all();
}

std::vector<ServerEvent> EventStream::wait_after(std::uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || last_id_ > after; });
  std::vector<ServerEvent> out;
  if (closed_) return out;
  for (const auto& e : events_) {
    if (e.id > after) out.push_back(e);
  }
  return out;
}

void EventStream::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventStream::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace t2s
