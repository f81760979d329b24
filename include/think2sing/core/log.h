#pragma once
// Logging to stderr. Levels: quiet (errors only), normal (warnings + info), verbose (+ debug).
// Thread-safe: each message is written whole under a lock, and a visible progress bar
// is cleared first so the two never interleave on one line.
#include <fmt/format.h>

#include <string_view>

namespace t2s {

enum class LogLevel { kQuiet = 0, kInfo = 1, kDebug = 2 };

void set_log_level(LogLevel level);
LogLevel log_level();

// Writes `prefix message\n` to stderr if `level` is enabled.
void log_message(LogLevel level, std::string_view prefix, std::string_view message);

template <typename... Args>
void log_info(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() >= LogLevel::kInfo) log_message(LogLevel::kInfo, "", fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_debug(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() >= LogLevel::kDebug) log_message(LogLevel::kDebug, "debug: ", fmt::format(f, std::forward<Args>(args)...));
}
// Warnings are shown unless --quiet.
template <typename... Args>
void log_warn(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() >= LogLevel::kInfo) log_message(LogLevel::kInfo, "warning: ", fmt::format(f, std::forward<Args>(args)...));
}

// The terminal line that a progress bar occupies; log_message clears it before writing.
// Used by the CLI progress bar only.
void set_status_line(std::string_view line);
void clear_status_line();

}  // namespace t2s
