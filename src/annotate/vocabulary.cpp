#include "think2sing/annotate/vocabulary.h"

#include <algorithm>
#include <array>

#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

struct Phrase {
  MotionKind kind;
  std::vector<std::string> synonyms;  // first = canonical
};

// Supplementary Table: eyebrows and mouth motions.
const std::vector<Phrase>& brow_mouth_phrases() {
  static const std::vector<Phrase> p = {
      {MotionKind::kBrowLower, {"lower", "furrow", "pull down"}},
      {MotionKind::kBrowRaise, {"raise", "lift", "arch"}},
      {MotionKind::kSmileSinging, {"smile", "smile with parted lips"}},
      {MotionKind::kSmileClosed, {"soft-smile", "smile with closed lips"}},
      {MotionKind::kFrown, {"frown", "downturn mouth"}},
  };
  return p;
}
const std::vector<std::string>& strongly_words() {
  static const std::vector<std::string> w = {"strongly", "sharply", "heavily", "significantly", "extremely"};
  return w;
}
const std::vector<std::string>& slightly_words() {
  static const std::vector<std::string> w = {"slightly", "gently", "mildly", "faintly", "a little"};
  return w;
}
// Supplementary Table: eyes.
const std::vector<Phrase>& eye_phrases() {
  static const std::vector<Phrase> p = {
      {MotionKind::kEyeWiden, {"widen", "open wide"}},
      {MotionKind::kEyeSquint, {"squint", "half-closed"}},
      {MotionKind::kEyeClose, {"close", "shut"}},
  };
  return p;
}
// Supplementary Table: neck. Third-person forms written; base forms accepted.
struct NeckPhrase {
  MotionKind kind;
  std::vector<std::string> written;
  std::vector<std::string> accepted;
};
const std::vector<NeckPhrase>& neck_phrases() {
  static const std::vector<NeckPhrase> p = {
      {MotionKind::kHeadUp, {"raises", "lifts"}, {"raise", "lift", "raises", "lifts", "tilts up", "tilt up"}},
      {MotionKind::kHeadDown, {"lowers", "drops"}, {"lower", "drop", "lowers", "drops", "nods", "nod", "tilts down", "tilt down"}},
      {MotionKind::kTurnLeft, {"turns left", "rotates left"}, {"turn left", "rotate left", "turns left", "rotates left"}},
      {MotionKind::kTurnRight, {"turns right", "rotates right"}, {"turn right", "rotate right", "turns right", "rotates right"}},
      {MotionKind::kTiltLeft, {"tilts left", "leans left"}, {"tilt left", "lean left", "tilts left", "leans left"}},
      {MotionKind::kTiltRight, {"tilts right", "leans right"}, {"tilt right", "lean right", "tilts right", "leans right"}},
      {MotionKind::kSway, {"sways to the rhythm", "shakes side to side"},
       {"sway to the rhythm", "shake side to side", "sways to the rhythm", "shakes side to side", "sways", "sway"}},
  };
  return p;
}

// Lowercase, single spaces, no final period: the form descriptions are compared in.
std::string normalise(std::string_view s) {
  std::string out = collapse_whitespace(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  while (!out.empty() && (out.back() == '.' || out.back() == '!')) out.pop_back();
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

const std::string& pick(const std::vector<std::string>& v, std::uint64_t variant, bool canonical) {
  return canonical ? v.front() : v[variant % v.size()];
}

// Mixes a variant per slot so that slots do not move in lock-step.
std::uint64_t mix(std::uint64_t v, std::uint64_t slot) {
  std::uint64_t z = v + 0x9E3779B97F4A7C15ull * (slot + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::string_view motion_kind_name(MotionKind k) {
  switch (k) {
    case MotionKind::kBrowLower: return "brow_lower";
    case MotionKind::kBrowRaise: return "brow_raise";
    case MotionKind::kSmileSinging: return "smile_singing";
    case MotionKind::kSmileClosed: return "smile_closed";
    case MotionKind::kFrown: return "frown";
    case MotionKind::kEyeWiden: return "eye_widen";
    case MotionKind::kEyeSquint: return "eye_squint";
    case MotionKind::kEyeClose: return "eye_close";
    case MotionKind::kHeadUp: return "head_up";
    case MotionKind::kHeadDown: return "head_down";
    case MotionKind::kTurnLeft: return "turn_left";
    case MotionKind::kTurnRight: return "turn_right";
    case MotionKind::kTiltLeft: return "tilt_left";
    case MotionKind::kTiltRight: return "tilt_right";
    case MotionKind::kSway: return "sway";
  }
  return "unknown";
}

Region motion_kind_region(MotionKind k) {
  switch (k) {
    case MotionKind::kBrowLower:
    case MotionKind::kBrowRaise: return Region::kEyebrows;
    case MotionKind::kSmileSinging:
    case MotionKind::kSmileClosed:
    case MotionKind::kFrown: return Region::kMouth;
    case MotionKind::kEyeWiden:
    case MotionKind::kEyeSquint:
    case MotionKind::kEyeClose: return Region::kEyes;
    default: return Region::kNeck;
  }
}

std::optional<MotionMeaning> parse_meaning(Region region, std::string_view description) {
  const std::string d = normalise(description);
  MotionMeaning m;
  m.region = region;
  if (region == Region::kEyebrows || region == Region::kMouth) {
    // Longest motion phrase that prefixes the description, then exactly one intensity adverb.
    const Phrase* best = nullptr;
    std::size_t best_len = 0;
    for (const auto& p : brow_mouth_phrases()) {
      if (motion_kind_region(p.kind) != region) continue;
      for (const auto& s : p.synonyms) {
        if (s.size() > best_len && starts_with(d, s) && (d.size() == s.size() || d[s.size()] == ' ')) {
          best = &p;
          best_len = s.size();
        }
      }
    }
    if (!best) return std::nullopt;
    std::string adverb(trim(std::string_view(d).substr(best_len)));
    m.kinds = {best->kind};
    if (std::find(strongly_words().begin(), strongly_words().end(), adverb) != strongly_words().end()) {
      m.intensity = MotionIntensity::kStrongly;
    } else if (std::find(slightly_words().begin(), slightly_words().end(), adverb) != slightly_words().end()) {
      m.intensity = MotionIntensity::kSlightly;
    } else {
      return std::nullopt;  // the template requires an intensity from the vocabulary
    }
    return m;
  }
  if (region == Region::kEyes) {
    constexpr std::string_view kPrefix = "the eyes ";
    if (!starts_with(d, kPrefix)) return std::nullopt;
    std::string_view state = std::string_view(d).substr(kPrefix.size());
    for (const auto& p : eye_phrases()) {
      for (const auto& s : p.synonyms) {
        // Third-person plural is the base form; "the eyes widens" is tolerated too.
        if (state == s || state == s + "s") {
          m.kinds = {p.kind};
          return m;
        }
      }
    }
    return std::nullopt;
  }
  // Neck.
  constexpr std::string_view kPrefix = "the head ";
  if (!starts_with(d, kPrefix)) return std::nullopt;
  std::string_view rest = std::string_view(d).substr(kPrefix.size());
  std::size_t pos = 0;
  while (pos <= rest.size()) {
    auto comma = rest.find(',', pos);
    std::string_view part = trim(rest.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    if (starts_with(part, "and ")) part = trim(part.substr(4));
    bool found = false;
    for (const auto& p : neck_phrases()) {
      if (std::find(p.accepted.begin(), p.accepted.end(), part) != p.accepted.end()) {
        if (std::find(m.kinds.begin(), m.kinds.end(), p.kind) == m.kinds.end()) m.kinds.push_back(p.kind);
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  if (m.kinds.empty()) return std::nullopt;
  return m;
}

std::string describe(const MotionMeaning& m, std::uint64_t variant, bool canonical) {
  if (m.region == Region::kEyebrows || m.region == Region::kMouth) {
    for (const auto& p : brow_mouth_phrases()) {
      if (m.kinds.empty() || p.kind != m.kinds.front()) continue;
      const auto& adverbs = m.intensity == MotionIntensity::kStrongly ? strongly_words() : slightly_words();
      return pick(p.synonyms, mix(variant, 0), canonical) + " " + pick(adverbs, mix(variant, 1), canonical);
    }
    return "";
  }
  if (m.region == Region::kEyes) {
    for (const auto& p : eye_phrases()) {
      if (!m.kinds.empty() && p.kind == m.kinds.front()) return "The eyes " + pick(p.synonyms, mix(variant, 0), canonical) + ".";
    }
    return "";
  }
  std::string out = "The head ";
  bool first = true;
  std::uint64_t slot = 0;
  for (MotionKind k : m.kinds) {
    for (const auto& p : neck_phrases()) {
      if (p.kind != k) continue;
      if (!first) out += ", ";
      out += pick(p.written, mix(variant, slot++), canonical);
      first = false;
    }
  }
  return out;
}

std::vector<std::string> vocabulary_listing() {
  std::vector<std::string> out;
  for (const auto& p : brow_mouth_phrases()) {
    std::string line = std::string(region_name(motion_kind_region(p.kind))) + ": <";
    for (std::size_t i = 0; i < p.synonyms.size(); ++i) line += (i ? "|" : "") + p.synonyms[i];
    line += "> <";
    std::vector<std::string> adverbs = strongly_words();
    adverbs.insert(adverbs.end(), slightly_words().begin(), slightly_words().end());
    for (std::size_t i = 0; i < adverbs.size(); ++i) line += (i ? "|" : "") + adverbs[i];
    out.push_back(line + ">");
  }
  for (const auto& p : eye_phrases()) {
    std::string line = "eyes: The eyes <";
    for (std::size_t i = 0; i < p.synonyms.size(); ++i) line += (i ? "|" : "") + p.synonyms[i];
    out.push_back(line + ">.");
  }
  for (const auto& p : neck_phrases()) {
    std::string line = "neck: The head <";
    for (std::size_t i = 0; i < p.written.size(); ++i) line += (i ? "|" : "") + p.written[i];
    out.push_back(line + "> (axes joined with ', ')");
  }
  return out;
}

}  // namespace t2s
