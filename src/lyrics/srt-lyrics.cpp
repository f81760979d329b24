// SRT and plain-text lyrics, and the format-detecting loader.
#include <algorithm>

#include "think2sing/core/error.h"
#include "think2sing/io/srt.h"
#include "think2sing/io/text-file.h"
#include "think2sing/lyrics/timed-lyrics.h"

namespace t2s {

TimedLyrics parse_srt_lyrics(std::string_view text, const std::string& source) {
  TimedLyrics out;
  out.format = LyricsFormat::kSrt;
  for (auto& block : parse_srt(text, source)) {
    if (block.end < block.start) {
      throw UserError(source + ":" + std::to_string(block.line_number) + ": end time is before start time");
    }
    LyricLine line;
    line.start = block.start;
    line.end = block.end;
    for (const auto& l : block.lines) {
      if (l.empty()) continue;
      if (!line.text.empty()) line.text += ' ';
      line.text += l;
    }
    if (line.text.empty()) continue;
    out.lines.push_back(std::move(line));
  }
  std::stable_sort(out.lines.begin(), out.lines.end(),
                   [](const LyricLine& a, const LyricLine& b) { return a.start < b.start; });
  for (std::size_t i = 0; i + 1 < out.lines.size(); ++i) {
    out.lines[i].end = std::min(out.lines[i].end, out.lines[i + 1].start);
  }
  return out;
}

TimedLyrics parse_plain_lyrics(std::string_view text, const std::string& /*source*/) {
  TimedLyrics out;
  out.format = LyricsFormat::kPlain;
  for (auto l : split_lines(text)) {
    auto t = trim(l);
    if (t.empty()) continue;
    LyricLine line;
    line.text = std::string(t);
    out.lines.push_back(std::move(line));
  }
  return out;
}

TimedLyrics load_lyrics(const std::filesystem::path& path) {
  std::string text = read_text_file(path);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string source = path.string();
  if (ext == ".lrc") return parse_lrc(text, source);
  if (ext == ".srt") return parse_srt_lyrics(text, source);
  if (ext == ".txt") return parse_plain_lyrics(text, source);
  // Unknown extension: sniff the first non-empty lines.
  auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size() && i < 5; ++i) {
    auto t = trim(lines[i]);
    if (t.empty()) continue;
    if (t.size() > 3 && t[0] == '[' && t[1] >= '0' && t[1] <= '9') return parse_lrc(text, source);
    if (t.find("-->") != std::string_view::npos) return parse_srt_lyrics(text, source);
  }
  return parse_plain_lyrics(text, source);
}

}  // namespace t2s
