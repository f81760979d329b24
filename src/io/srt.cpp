#include "think2sing/io/srt.h"

#include <cmath>
#include <cstdio>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// Parses an unsigned decimal integer of at most `max_digits` digits.
bool parse_uint(std::string_view s, std::size_t max_digits, long* out) {
  if (!all_digits(s) || s.size() > max_digits) return false;
  long v = 0;
  for (char c : s) v = v * 10 + (c - '0');
  *out = v;
  return true;
}

// Splits "A --> B[ extra]" into the two time strings; false if there is no arrow.
bool split_time_line(std::string_view line, std::string_view* a, std::string_view* b, std::string_view* rest) {
  auto arrow = line.find("-->");
  if (arrow == std::string_view::npos) return false;
  *a = trim(line.substr(0, arrow));
  std::string_view right = trim(line.substr(arrow + 3));
  auto sp = right.find_first_of(" \t");
  *b = sp == std::string_view::npos ? right : right.substr(0, sp);
  *rest = sp == std::string_view::npos ? std::string_view{} : trim(right.substr(sp));
  return true;
}

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw UserError(source + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

bool parse_srt_time(std::string_view t, double* seconds) {
  t = trim(t);
  // HH:MM:SS[,.]mmm
  auto c1 = t.find(':');
  if (c1 == std::string_view::npos) return false;
  auto c2 = t.find(':', c1 + 1);
  if (c2 == std::string_view::npos) return false;
  auto sep = t.find_first_of(",.", c2 + 1);
  long h, m, s, frac = 0;
  if (!parse_uint(t.substr(0, c1), 4, &h) || !parse_uint(t.substr(c1 + 1, c2 - c1 - 1), 2, &m)) return false;
  std::string_view sec = sep == std::string_view::npos ? t.substr(c2 + 1) : t.substr(c2 + 1, sep - c2 - 1);
  if (!parse_uint(sec, 2, &s)) return false;
  double frac_s = 0.0;
  if (sep != std::string_view::npos) {
    std::string_view f = t.substr(sep + 1);
    if (!parse_uint(f, 3, &frac)) return false;
    frac_s = static_cast<double>(frac) / std::pow(10.0, static_cast<double>(f.size()));
  }
  if (m > 59 || s > 59) return false;
  *seconds = static_cast<double>(h) * 3600.0 + static_cast<double>(m) * 60.0 + static_cast<double>(s) + frac_s;
  return true;
}

std::string format_srt_time(double seconds) {
  if (!(seconds >= 0.0)) seconds = 0.0;
  auto total_ms = static_cast<long long>(std::llround(seconds * 1000.0));
  long long ms = total_ms % 1000;
  long long s = (total_ms / 1000) % 60;
  long long m = (total_ms / 60000) % 60;
  long long h = total_ms / 3600000;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld,%03lld", h, m, s, ms);
  return buf;
}

std::vector<SrtBlock> parse_srt(std::string_view text, const std::string& source) {
  std::vector<SrtBlock> blocks;
  auto lines = split_lines(text);
  SrtBlock* current = nullptr;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::string_view line = lines[i];
    std::string_view t = trim(line);
    if (t.empty()) {
      current = nullptr;
      continue;
    }
    std::string_view a, b, rest;
    if (current == nullptr) {
      // Expect an optional index line, then a time line.
      if (all_digits(t) && i + 1 < lines.size() && !trim(lines[i + 1]).empty()) continue;  // index line
      if (!split_time_line(t, &a, &b, &rest)) {
        fail(source, line_no, "expected a time line 'HH:MM:SS,mmm --> HH:MM:SS,mmm', found '" +
                                  std::string(t.substr(0, 60)) + "'");
      }
      SrtBlock block;
      block.line_number = line_no;
      if (!parse_srt_time(a, &block.start)) fail(source, line_no, "bad start time '" + std::string(a) + "'");
      if (!parse_srt_time(b, &block.end)) fail(source, line_no, "bad end time '" + std::string(b) + "'");
      blocks.push_back(std::move(block));
      current = &blocks.back();
      continue;
    }
    current->lines.emplace_back(trim(line));
  }
  return blocks;
}

std::string write_srt(const std::vector<SrtBlock>& blocks) {
  std::string out;
  int index = 1;
  for (const auto& b : blocks) {
    out += std::to_string(index++);
    out += '\n';
    out += format_srt_time(b.start);
    out += " --> ";
    out += format_srt_time(b.end);
    out += '\n';
    for (const auto& l : b.lines) {
      out += l;
      out += '\n';
    }
    out += '\n';
  }
  return out;
}

}  // namespace t2s
