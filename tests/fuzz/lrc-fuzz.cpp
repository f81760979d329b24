// libFuzzer target: LRC lyrics (lyrics/timed-lyrics.h) as load_lyrics reads them: UTF-8 check,
// then parse_lrc. A UserError is the expected answer to a bad file; anything else (another exception,
// a sanitizer report) is a finding. Invariants checked: finite times, timed lines in order, and that
// what write_lrc writes parses again.
#include <cmath>
#include <optional>

#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"
#include "think2sing/lyrics/timed-lyrics.h"

using namespace t2s;

namespace {
void check(const TimedLyrics& l) {
  double last = -1.0;
  for (const auto& line : l.lines) {
    if (!std::isfinite(line.start) || !std::isfinite(line.end)) __builtin_trap();
    if (line.timed() && line.start < last) __builtin_trap();
    if (line.timed()) last = line.start;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text;
  try {
    text = checked_utf8_text(std::string(fuzz::as_text(data, size)), "fuzz.lrc");
  } catch (const UserError&) {
    return 0;
  }
  std::optional<TimedLyrics> lyrics;
  try {
    lyrics = parse_lrc(text, "fuzz.lrc");
  } catch (const UserError&) {
  }
  if (lyrics) {
    check(*lyrics);
    check(parse_lrc(write_lrc(*lyrics), "written.lrc"));  // must not throw: think2sing wrote it
  }
  try {
    check(parse_plain_lyrics(text, "fuzz.txt"));
  } catch (const UserError&) {
  }
  return 0;
}
