// LRC lyrics: parse and write (see timed-lyrics.h for the conventions).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"
#include "think2sing/lyrics/timed-lyrics.h"

namespace t2s {
namespace {

bool digits(std::string_view s, std::size_t max_len) {
  if (s.empty() || s.size() > max_len) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

long to_long(std::string_view s) {
  long v = 0;
  for (char c : s) v = v * 10 + (c - '0');
  return v;
}

// "mm:ss", "mm:ss.xx", "mm:ss.xxx" or "mm:ss:xx" -> seconds.
bool parse_lrc_time(std::string_view t, double* out) {
  auto colon = t.find(':');
  if (colon == std::string_view::npos) return false;
  std::string_view mm = t.substr(0, colon);
  std::string_view rest = t.substr(colon + 1);
  auto sep = rest.find_first_of(".:");
  std::string_view ss = sep == std::string_view::npos ? rest : rest.substr(0, sep);
  std::string_view frac = sep == std::string_view::npos ? std::string_view{} : rest.substr(sep + 1);
  if (!digits(mm, 3) || !digits(ss, 2) || (sep != std::string_view::npos && !digits(frac, 3))) return false;
  long s = to_long(ss);
  if (s > 59) return false;
  double f = frac.empty() ? 0.0 : static_cast<double>(to_long(frac)) / std::pow(10.0, static_cast<double>(frac.size()));
  *out = static_cast<double>(to_long(mm)) * 60.0 + static_cast<double>(s) + f;
  return true;
}

bool is_tag_key(std::string_view key) {
  if (key.empty()) return false;
  return std::all_of(key.begin(), key.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '#'; });
}


[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw UserError(source + ":" + std::to_string(line) + ": " + what);
}

// Splits the text part of a line into enhanced-LRC words; returns the plain text.
std::string parse_words(std::string_view text, double line_start, std::vector<LyricWord>* words,
                        const std::string& source, int line_no) {
  std::string plain;
  double seg_start = line_start;
  bool any_tag = false;
  std::size_t pos = 0;
  std::string segment;
  auto flush = [&](double seg_end) {
    std::string w = collapse_whitespace(segment);
    if (!w.empty()) words->push_back({seg_start, seg_end, w});
    segment.clear();
  };
  while (pos < text.size()) {
    if (text[pos] == '<') {
      // A tag ends at the next '>' unless another '<' comes first: then this '<' is text (and
      // stays text when write_lrc puts a word time right after it).
      auto close = text.find_first_of("<>", pos + 1);
      if (close != std::string_view::npos && text[close] == '<') close = std::string_view::npos;
      double t;
      if (close != std::string_view::npos && parse_lrc_time(text.substr(pos + 1, close - pos - 1), &t)) {
        // A tag must not go back from the one before it, nor from the line's time when words come
        // before it (they start there); within 5 ms it is taken as equal, so that stored times never
        // go back and write_lrc's rounding keeps them in order.
        const bool words_before = !collapse_whitespace(segment).empty();
        if ((any_tag || words_before) && t + 0.005 < seg_start)
          fail(source, line_no, "word time tag '" + std::string(text.substr(pos, close - pos + 1)) + "' is earlier than " +
                                    (any_tag ? "the one before it" : "its line's time, where the words before it start") +
                                    ": word times must not go back");
        if (any_tag || words_before) t = std::max(t, seg_start);
        any_tag = true;
        flush(t);
        seg_start = t;
        pos = close + 1;
        continue;
      }
      if (close != std::string_view::npos && text.substr(pos + 1, close - pos - 1).find(':') != std::string_view::npos &&
          digits(text.substr(pos + 1, 1), 1)) {
        fail(source, line_no, "malformed word time tag '" + std::string(text.substr(pos, close - pos + 1)) + "'");
      }
    }
    segment += text[pos];
    plain += text[pos];
    ++pos;
  }
  if (any_tag) {
    flush(-1.0);
  } else {
    words->clear();
  }
  return collapse_whitespace(plain);
}

}  // namespace

TimedLyrics parse_lrc(std::string_view text, const std::string& source) {
  TimedLyrics out;
  out.format = LyricsFormat::kLrc;
  struct Entry {
    double time;
    LyricLine line;
    bool terminator;  // an empty time-tagged line: ends the previous line
  };
  std::vector<Entry> entries;
  auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::string_view l = trim(lines[i]);
    if (l.empty()) continue;
    if (l.front() != '[') fail(source, line_no, "line has no time tag '[mm:ss.xx]'");
    std::vector<double> times;
    std::size_t pos = 0;
    while (pos < l.size() && l[pos] == '[') {
      auto close = l.find(']', pos);
      if (close == std::string_view::npos) fail(source, line_no, "unclosed '[' tag");
      std::string_view inner = l.substr(pos + 1, close - pos - 1);
      double t;
      if (parse_lrc_time(inner, &t)) {
        times.push_back(t);
        pos = close + 1;
        continue;
      }
      auto colon = inner.find(':');
      std::string_view key = colon == std::string_view::npos ? inner : inner.substr(0, colon);
      if (times.empty() && colon != std::string_view::npos && is_tag_key(key)) {
        std::string k(key);
        std::transform(k.begin(), k.end(), k.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        out.tags[k] = std::string(trim(inner.substr(colon + 1)));
        pos = close + 1;
        continue;
      }
      fail(source, line_no, "malformed time tag '[" + std::string(inner.substr(0, 40)) + "]'");
    }
    if (times.empty()) continue;  // metadata-only line
    std::string_view rest = l.substr(pos);
    for (double t : times) {
      Entry e;
      e.time = t;
      e.line.start = t;
      e.line.text = parse_words(rest, t, &e.line.words, source, line_no);
      e.terminator = e.line.text.empty();
      entries.push_back(std::move(e));
    }
  }

  double offset = 0.0;
  if (auto it = out.tags.find("offset"); it != out.tags.end()) {
    char* end = nullptr;
    errno = 0;
    long ms = std::strtol(it->second.c_str(), &end, 10);
    if (end == it->second.c_str() || *end != '\0') fail(source, 0, "bad [offset:] tag '" + it->second + "'");
    // Beyond the longest time a tag can hold (999:59.999): a typo, not an offset.
    if (errno == ERANGE || std::labs(ms) > 999L * 60'000 + 59'999)
      fail(source, 0, "[offset:] tag '" + it->second + "' is out of range (at most 999:59.999 in milliseconds)");
    offset = static_cast<double>(ms) / 1000.0;
  }
  double length = -1.0;
  if (auto it = out.tags.find("length"); it != out.tags.end()) {
    double t;
    if (parse_lrc_time(trim(it->second), &t)) length = t;
  }

  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.time < b.time; });
  // A negative offset can move a time past the longest a tag can hold; write_lrc could not write it.
  constexpr double kMaxTime = 999 * 60 + 59.994;  // 999:59.99 once rounded to centiseconds
  auto shift = [&](double t) {
    if (t < 0) return t;
    const double shifted = std::max(0.0, t - offset);
    if (shifted > kMaxTime) fail(source, 0, "a time (after [offset:]) is past 999:59.99");
    return shifted;
  };
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (entries[k].terminator) continue;
    LyricLine line = std::move(entries[k].line);
    line.start = shift(line.start);
    double end = -1.0;
    if (k + 1 < entries.size()) {
      end = shift(entries[k + 1].time);
    } else if (!line.words.empty() && line.words.back().end >= 0) {
      end = shift(line.words.back().end);
    } else if (length > 0) {
      end = shift(length);
    }
    for (auto& w : line.words) {
      w.start = shift(w.start);
      // a word without an end tag ends with its line, and never before it starts (so that write_lrc
      // writes no time going back: a word may start after its line's end)
      w.end = w.end >= 0 ? shift(w.end) : end < 0 ? -1.0 : std::max(end, w.start);
    }
    line.end = end;
    out.lines.push_back(std::move(line));
  }
  return out;
}

namespace {
std::string lrc_time(double t) {
  if (t < 0) t = 0;
  auto cs = static_cast<long long>(std::llround(t * 100.0));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld.%02lld", cs / 6000, (cs / 100) % 60, cs % 100);
  return buf;
}
}  // namespace

std::string write_lrc(const TimedLyrics& lyrics) {
  std::string out;
  for (const auto& [k, v] : lyrics.tags) {
    if (k == "offset") continue;  // times below are already shifted
    out += "[" + k + ":" + v + "]\n";
  }
  for (std::size_t i = 0; i < lyrics.lines.size(); ++i) {
    const auto& line = lyrics.lines[i];
    out += "[" + lrc_time(line.start) + "]";
    if (line.words.empty()) {
      // Text that begins with '[' would read as a tag: a space keeps it text (parse_lrc trims it).
      if (!line.text.empty() && line.text.front() == '[') out += ' ';
      out += line.text;
    } else {
      for (std::size_t w = 0; w < line.words.size(); ++w) {
        const auto& word = line.words[w];
        out += "<" + lrc_time(word.start) + ">" + word.text;
        bool contiguous = w + 1 < line.words.size() && std::abs(line.words[w + 1].start - word.end) < 0.005;
        if (!contiguous && word.end >= 0) out += "<" + lrc_time(word.end) + ">";
        if (w + 1 < line.words.size()) out += " ";
      }
    }
    out += "\n";
    bool gap = line.end >= 0 && (i + 1 == lyrics.lines.size() || lyrics.lines[i + 1].start - line.end > 0.005);
    if (gap) out += "[" + lrc_time(line.end) + "]\n";
  }
  return out;
}

}  // namespace t2s
