#include "think2sing/subtitles/motion-subtitle.h"

#include <algorithm>

#include "think2sing/core/error.h"
#include "think2sing/io/srt.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw UserError(source + ":" + std::to_string(line) + ": " + what);
}

// "<region>: <description>" or "<region> <description>" -> subtitle fields.
void parse_event_text(std::string_view text, MotionSubtitle* sub, const std::string& source, int line) {
  text = trim(text);
  auto sep = text.find_first_of(": \t");
  std::string_view region = sep == std::string_view::npos ? text : text.substr(0, sep);
  auto r = parse_region(region);
  if (!r) {
    fail(source, line, "unknown region '" + std::string(region.substr(0, 40)) +
                           "' (expected eyebrows, eyes, mouth or neck)");
  }
  std::string_view rest = sep == std::string_view::npos ? std::string_view{} : text.substr(sep);
  rest = trim(rest);
  if (!rest.empty() && rest.front() == ':') rest = trim(rest.substr(1));
  if (rest.empty()) fail(source, line, "missing motion description after region '" + std::string(region) + "'");
  // Written back as SRT, a description holding "-->" would read as a time line.
  if (rest.find("-->") != std::string_view::npos) fail(source, line, "a motion description cannot contain '-->' (one event per line)");
  sub->region = *r;
  sub->description = std::string(rest);
}

}  // namespace

std::string_view region_name(Region r) {
  switch (r) {
    case Region::kEyebrows: return "eyebrows";
    case Region::kEyes: return "eyes";
    case Region::kMouth: return "mouth";
    case Region::kNeck: return "neck";
  }
  return "unknown";
}

std::optional<Region> parse_region(std::string_view name) {
  std::string n = lower(trim(name));
  if (n == "eyebrows" || n == "eyebrow" || n == "brows" || n == "brow") return Region::kEyebrows;
  if (n == "eyes" || n == "eye") return Region::kEyes;
  if (n == "mouth" || n == "lips") return Region::kMouth;
  if (n == "neck" || n == "head" || n == "neck pose") return Region::kNeck;
  return std::nullopt;
}

std::vector<MotionSubtitle> parse_motion_subtitles(std::string_view text, const std::string& source) {
  // Split into lines; one-line-form lines are handled here, the rest goes through the SRT parser.
  std::vector<MotionSubtitle> out;
  std::string srt_part;
  auto lines = split_lines(text);
  std::vector<int> srt_line_numbers;  // original line number of each line kept for the SRT parser
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::string_view t = trim(lines[i]);
    auto arrow = t.find("-->");
    if (arrow != std::string_view::npos) {
      // One-line form: the end time is followed by ':' and the event on the same line.
      std::string_view right = trim(t.substr(arrow + 3));
      // The end time is HH:MM:SS,mmm: find the ':' after the time (the third colon).
      std::size_t colon = std::string_view::npos;
      int seen = 0;
      for (std::size_t k = 0; k < right.size(); ++k) {
        if (right[k] == ':' && ++seen == 3) {
          colon = k;
          break;
        }
      }
      if (colon != std::string_view::npos) {
        MotionSubtitle sub;
        sub.line_number = line_no;
        if (!parse_srt_time(t.substr(0, arrow), &sub.start)) fail(source, line_no, "bad start time");
        if (!parse_srt_time(right.substr(0, colon), &sub.end)) fail(source, line_no, "bad end time");
        parse_event_text(right.substr(colon + 1), &sub, source, line_no);
        if (sub.end < sub.start) fail(source, line_no, "end time is before start time");
        out.push_back(std::move(sub));
        srt_part += '\n';  // keep line numbers aligned
        continue;
      }
    }
    srt_part.append(lines[i]);
    srt_part += '\n';
  }
  for (const auto& block : parse_srt(srt_part, source)) {
    if (block.end < block.start) fail(source, block.line_number, "end time is before start time");
    int text_line = block.line_number;
    bool any = false;
    for (const auto& l : block.lines) {
      ++text_line;
      if (trim(l).empty()) continue;
      MotionSubtitle sub;
      sub.start = block.start;
      sub.end = block.end;
      sub.line_number = block.line_number;
      parse_event_text(l, &sub, source, text_line);
      out.push_back(std::move(sub));
      any = true;
    }
    if (!any) fail(source, block.line_number, "subtitle block has no '<region>: <description>' text");
  }
  std::stable_sort(out.begin(), out.end(), [](const MotionSubtitle& a, const MotionSubtitle& b) {
    return a.line_number < b.line_number;
  });
  return out;
}

std::vector<MotionSubtitle> load_motion_subtitles(const std::filesystem::path& path) {
  return parse_motion_subtitles(read_text_file(path), path.string());
}

std::string write_motion_subtitles(std::vector<MotionSubtitle> subs) {
  std::stable_sort(subs.begin(), subs.end(), [](const MotionSubtitle& a, const MotionSubtitle& b) {
    if (a.start != b.start) return a.start < b.start;
    return static_cast<int>(a.region) < static_cast<int>(b.region);
  });
  std::vector<SrtBlock> blocks;
  blocks.reserve(subs.size());
  for (const auto& s : subs) {
    SrtBlock b;
    b.start = s.start;
    b.end = s.end;
    b.lines.push_back(std::string(region_name(s.region)) + ": " + s.description);
    blocks.push_back(std::move(b));
  }
  return write_srt(blocks);
}

}  // namespace t2s
