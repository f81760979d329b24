#pragma once
// Lyrics with (optional) timing: the text side of the paper's subtitle units.
// Three sources: LRC (incl. enhanced word times), SRT, plain text (no timing).
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

struct LyricWord {
  double start = -1.0;  // seconds, -1 when unknown
  double end = -1.0;
  std::string text;
};

struct LyricLine {
  double start = -1.0;  // seconds; -1 when the line is untimed (plain text)
  double end = -1.0;    // seconds; -1 when unknown (e.g. last LRC line without [length:])
  std::string text;
  std::vector<LyricWord> words;  // enhanced LRC only
  bool timed() const { return start >= 0.0; }
};

enum class LyricsFormat { kLrc, kSrt, kPlain };

struct TimedLyrics {
  LyricsFormat format = LyricsFormat::kPlain;
  std::vector<LyricLine> lines;                 // sorted by start when timed
  std::map<std::string, std::string> tags;      // LRC metadata: ti, ar, al, by, offset, length, ...
  bool timed() const { return format != LyricsFormat::kPlain; }
};

// LRC: `[mm:ss.xx]text`, several time tags per line, `<mm:ss.xx>` word times, metadata tags,
// `[offset:+/-ms]` (positive shows lyrics earlier: t = tag - offset). Lines are sorted by time;
// each line ends where the next begins (the last at [length:] or its last word time, else -1).
// Throws UserError "SOURCE:LINE: ..." on malformed time tags.
TimedLyrics parse_lrc(std::string_view text, const std::string& source);

// SRT lyrics: one line per block (multi-line blocks joined with a space), sorted by start;
// an end overlapping the next line's start is clipped to it.
TimedLyrics parse_srt_lyrics(std::string_view text, const std::string& source);

// Plain text: one lyric line per non-empty line, untimed.
TimedLyrics parse_plain_lyrics(std::string_view text, const std::string& source);

// Reads a lyrics file; the format comes from the extension (.lrc, .srt, .txt) or, failing that,
// from the content. Throws InputError for unreadable / non-UTF-8 files, UserError for bad syntax.
TimedLyrics load_lyrics(const std::filesystem::path& path);

// Writes LRC with centisecond time tags and word times when present.
std::string write_lrc(const TimedLyrics& lyrics);

}  // namespace t2s
