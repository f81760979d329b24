#include "think2sing/core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace t2s {
namespace {
std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_mutex;
std::string g_status;  // currently drawn status line, empty when none

void erase_status_locked() {
  if (!g_status.empty()) std::fputs("\r\033[2K", stderr);
}
void draw_status_locked() {
  if (!g_status.empty()) std::fputs(g_status.c_str(), stderr);
}
}  // namespace

void set_log_level(LogLevel level) { g_level = level; }
LogLevel log_level() { return g_level; }

void log_message(LogLevel level, std::string_view prefix, std::string_view message) {
  if (g_level < level) return;
  std::lock_guard lock(g_mutex);
  erase_status_locked();
  std::string line;
  line.reserve(prefix.size() + message.size() + 1);
  line.append(prefix).append(message).push_back('\n');
  std::fputs(line.c_str(), stderr);
  draw_status_locked();
  std::fflush(stderr);
}

void set_status_line(std::string_view line) {
  std::lock_guard lock(g_mutex);
  erase_status_locked();
  g_status.assign(line);
  draw_status_locked();
  std::fflush(stderr);
}

void clear_status_line() {
  std::lock_guard lock(g_mutex);
  erase_status_locked();
  g_status.clear();
  std::fflush(stderr);
}

}  // namespace t2s
