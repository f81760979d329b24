#pragma once
// SubRip (.srt) blocks: an optional index line, `HH:MM:SS,mmm --> HH:MM:SS,mmm`, text lines,
// a blank line. Shared by timed lyrics and motion subtitles.
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

struct SrtBlock {
  double start = 0.0;  // seconds
  double end = 0.0;    // seconds
  std::vector<std::string> lines;  // text lines, without line endings
  int line_number = 0;             // 1-based line of the time line in the source
};

// Parses SRT text. Accepts BOM-less UTF-8 (see read_text_file), CRLF/LF/CR, a missing final
// newline, missing index lines, '.' as well as ',' before milliseconds, 1-3 fraction digits.
// Blocks are returned in file order (callers decide about ordering).
// Throws UserError "SOURCE:LINE: ..." on a malformed time line or text outside a block.
std::vector<SrtBlock> parse_srt(std::string_view text, const std::string& source);

// Writes blocks numbered from 1, times as HH:MM:SS,mmm, CRLF-free, each block followed by a blank line.
std::string write_srt(const std::vector<SrtBlock>& blocks);

// "HH:MM:SS,mmm" for a non-negative time in seconds (rounded to the millisecond).
std::string format_srt_time(double seconds);

// Parses "HH:MM:SS,mmm" (or with '.'); returns false when malformed or out of range.
bool parse_srt_time(std::string_view text, double* seconds);

}  // namespace t2s
