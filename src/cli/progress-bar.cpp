#include "progress-bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "options.h"
#include "think2sing/core/log.h"

namespace t2s::cli {
namespace {
constexpr double kShowAfterSeconds = 2.0;
constexpr double kRedrawSeconds = 0.1;

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  auto t = static_cast<long long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%02lld:%02lld", t / 60, t % 60);
  }
  return buf;
}
}  // namespace

ProgressBar::ProgressBar(std::string label, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      enabled_(!ui_settings().quiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

Progress ProgressBar::progress() {
  return Progress([this](std::int64_t step, std::int64_t total, std::string_view message) { update(step, total, message); });
}

void ProgressBar::finish() {
  std::lock_guard lock(mutex_);
  if (shown_) clear_status_line();
  shown_ = false;
}

std::string ProgressBar::format(const std::string& label, std::int64_t step, std::int64_t total, double elapsed,
                                const std::string& unit, std::string_view message) {
  std::string line = label + " ";
  double rate = elapsed > 0 ? static_cast<double>(step) / elapsed : 0.0;
  char buf[160];
  if (total > 0) {
    double frac = std::clamp(static_cast<double>(step) / static_cast<double>(total), 0.0, 1.0);
    constexpr int kWidth = 24;
    int filled = static_cast<int>(frac * kWidth);
    line += "[";
    line.append(static_cast<std::size_t>(filled), '=');
    if (filled < kWidth) line += '>';
    line.append(static_cast<std::size_t>(std::max(0, kWidth - filled - 1)), ' ');
    line += "]";
    double eta = rate > 0 ? static_cast<double>(total - step) / rate : NAN;
    std::snprintf(buf, sizeof buf, " %3.0f%% %lld/%lld %.1f %s/s ETA %s", frac * 100.0, static_cast<long long>(step),
                  static_cast<long long>(total), rate, unit.c_str(), clock_text(eta).c_str());
  } else {
    std::snprintf(buf, sizeof buf, " %lld %.1f %s/s elapsed %s", static_cast<long long>(step), rate, unit.c_str(),
                  clock_text(elapsed).c_str());
  }
  line += buf;
  if (!message.empty()) {
    line += "  ";
    line.append(message.substr(0, 60));
  }
  return line;
}

void ProgressBar::update(std::int64_t step, std::int64_t total, std::string_view message) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  auto now = std::chrono::steady_clock::now();
  double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < kShowAfterSeconds) return;
  if (shown_ && std::chrono::duration<double>(now - last_draw_).count() < kRedrawSeconds && step < total) return;
  last_draw_ = now;
  shown_ = true;
  set_status_line(format(label_, step, total, elapsed, unit_, message));
}

}  // namespace t2s::cli
