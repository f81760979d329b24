#pragma once
// Motion subtitles (paper §Motion Subtitle): timed, region-specific motion descriptions.
// File form: standard SRT blocks whose text is `<region>: <description>`, so that players and
// ffmpeg read them. The parser also accepts the paper's one-line form
//   `<start> --> <end>: <region> <description>`
// Validation of vocabulary and timing (no overlaps, minimum durations) is the annotate stage's
// validator; this file only knows the syntax.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

enum class Region { kEyebrows = 0, kEyes = 1, kMouth = 2, kNeck = 3 };
inline constexpr std::array<Region, 4> kAllRegions = {Region::kEyebrows, Region::kEyes, Region::kMouth, Region::kNeck};

std::string_view region_name(Region r);
// "eyebrows", "eyes", "mouth", "neck" (case-insensitive; "brows", "eyebrow", "head" accepted).
std::optional<Region> parse_region(std::string_view name);

struct MotionSubtitle {
  double start = 0.0;  // seconds
  double end = 0.0;    // seconds
  Region region = Region::kMouth;
  std::string description;
  int line_number = 0;  // 1-based source line of the time line, 0 when not parsed from a file
};

// Parses either form (they may be mixed). Errors: UserError "SOURCE:LINE: ..." for a bad time
// line, an unknown region, a missing description, or a block whose end is before its start.
std::vector<MotionSubtitle> parse_motion_subtitles(std::string_view text, const std::string& source);

// Reads a file (UTF-8, size-limited) and parses it.
std::vector<MotionSubtitle> load_motion_subtitles(const std::filesystem::path& path);

// Writes SRT blocks sorted by (start, region), one event per block: `region: description`.
std::string write_motion_subtitles(std::vector<MotionSubtitle> subtitles);

}  // namespace t2s
