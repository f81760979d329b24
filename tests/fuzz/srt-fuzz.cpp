// libFuzzer target: SubRip text as the three readers take it: io/srt.h (blocks), SRT lyrics, and
// motion subtitles (both the SRT form and the paper's one-line form). A UserError is the expected
// answer to a bad file; anything else is a finding. What write_motion_subtitles writes must parse.
#include <cmath>
#include <optional>

#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/io/srt.h"
#include "think2sing/io/text-file.h"
#include "think2sing/lyrics/timed-lyrics.h"
#include "think2sing/subtitles/motion-subtitle.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text;
  try {
    text = checked_utf8_text(std::string(fuzz::as_text(data, size)), "fuzz.srt");
  } catch (const UserError&) {
    return 0;
  }
  try {
    for (const auto& b : parse_srt(text, "fuzz.srt"))
      if (!std::isfinite(b.start) || !std::isfinite(b.end) || b.start < 0) __builtin_trap();
  } catch (const UserError&) {
  }
  try {
    (void)parse_srt_lyrics(text, "fuzz.srt");
  } catch (const UserError&) {
  }
  std::optional<std::vector<MotionSubtitle>> subs;
  try {
    subs = parse_motion_subtitles(text, "fuzz.srt");
  } catch (const UserError&) {
  }
  if (subs) {
    for (const auto& s : *subs)
      if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.end < s.start) __builtin_trap();
    const auto again = parse_motion_subtitles(write_motion_subtitles(*subs), "written.srt");  // must not throw
    if (again.size() != subs->size()) __builtin_trap();
  }
  return 0;
}
