#include "think2sing/eval/lip-articulation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool integer(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

double target_of(PhoneClass c) {
  switch (c) {
    case PhoneClass::kOpen: return 1.0;
    case PhoneClass::kMidRounded:
    case PhoneClass::kMidSpread: return 0.6;
    case PhoneClass::kCloseRounded:
    case PhoneClass::kCloseSpread: return 0.35;
    case PhoneClass::kConsonant: return 0.15;
    case PhoneClass::kBilabial:
    case PhoneClass::kSilence: return 0.0;
  }
  return 0.0;
}

bool vowel(PhoneClass c) { return c != PhoneClass::kSilence && c != PhoneClass::kBilabial && c != PhoneClass::kConsonant; }


}  // namespace

PhoneClass phone_class(std::string_view raw) {
  std::string p = lower(raw);
  // strip stress digits (ARPAbet "AA1") and IPA stress/length marks
  while (!p.empty() && (std::isdigit(static_cast<unsigned char>(p.back())) || p.back() == ':')) p.pop_back();
  for (const char* mark : {"\xCB\x88", "\xCB\x8C", "\xCB\x90"}) {
    for (std::size_t at; (at = p.find(mark)) != std::string::npos;) p.erase(at, 2);
  }
  if (p.empty() || p == "pau" || p == "sil" || p == "sp" || p == "br" || p == "spn" || p == "#" || p == "h#") return PhoneClass::kSilence;
  if (p == "m" || p == "b" || p == "p" || p == "my" || p == "by" || p == "py") return PhoneClass::kBilabial;
  // ARPAbet vowels (CMU, Festival) first: two letters
  if (p == "aa" || p == "ae" || p == "ah" || p == "ay" || p == "aw") return PhoneClass::kOpen;
  if (p == "ao" || p == "ow" || p == "oy") return PhoneClass::kMidRounded;
  if (p == "uw" || p == "uh") return PhoneClass::kCloseRounded;
  if (p == "eh" || p == "ey" || p == "er" || p == "ax") return PhoneClass::kMidSpread;
  if (p == "iy" || p == "ih") return PhoneClass::kCloseSpread;
  // one-letter romaji (HTS Japanese) and IPA
  static const std::vector<std::pair<std::string, PhoneClass>> kVowels = {
      {"a", PhoneClass::kOpen},         {"\xC9\x91", PhoneClass::kOpen},      {"\xC3\xA6", PhoneClass::kOpen},
      {"\xCA\x8C", PhoneClass::kOpen},  {"\xC9\x90", PhoneClass::kOpen},      {"\xC3\xA4", PhoneClass::kOpen},
      {"o", PhoneClass::kMidRounded},   {"\xC9\x94", PhoneClass::kMidRounded},
      {"u", PhoneClass::kCloseRounded}, {"\xCA\x8A", PhoneClass::kCloseRounded}, {"\xC9\xAF", PhoneClass::kCloseRounded},
      {"e", PhoneClass::kMidSpread},    {"\xC9\x9B", PhoneClass::kMidSpread}, {"\xC9\x99", PhoneClass::kMidSpread},
      {"i", PhoneClass::kCloseSpread},  {"\xC9\xAA", PhoneClass::kCloseSpread},
  };
  for (const auto& [v, c] : kVowels)
    if (p == v || (p.size() > v.size() && p.compare(0, v.size(), v) == 0 && static_cast<unsigned char>(p[v.size()]) >= 0x80))
      return c;  // a vowel with diacritics
  // Japanese devoiced vowels (HTS: capital I, U) are lowered above; "N" and "cl" are consonants
  return PhoneClass::kConsonant;
}

std::vector<LabelledPhone> parse_phone_labels(std::string_view text, const std::string& source, double offset_s) {
  std::vector<LabelledPhone> out;
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string a, b, label;
    fields >> a >> b >> label;
    if (label.empty()) throw InputError(source, "line " + std::to_string(n) + ": expected 'start end phone'");
    double s = 0, e = 0;
    try {
      if (integer(a) && integer(b)) {  // HTS: 100 ns units
        s = std::stod(a) * 1e-7;
        e = std::stod(b) * 1e-7;
      } else {
        std::size_t used_a = 0, used_b = 0;
        s = std::stod(a, &used_a);
        e = std::stod(b, &used_b);
        if (used_a != a.size() || used_b != b.size()) throw std::invalid_argument("trailing");
      }
    } catch (const std::exception&) {
      throw InputError(source, "line " + std::to_string(n) + ": times '" + a + "' '" + b + "' are not numbers");
    }
    if (!std::isfinite(s) || !std::isfinite(e) || e < s)
      throw InputError(source, "line " + std::to_string(n) + ": times must be finite with the end at or after the start");
    // full-context label: the current phone sits between '-' and '+'
    const auto minus = label.find('-'), plus = label.find('+');
    if (minus != std::string::npos && plus != std::string::npos && plus > minus) label = label.substr(minus + 1, plus - minus - 1);
    out.push_back({s - offset_s, e - offset_s, label});
  }
  return out;
}

std::vector<LabelledPhone> read_phone_labels(const std::filesystem::path& path, double offset_s) {
  return parse_phone_labels(read_text_file(path), path.string(), offset_s);
}

LipMetrics lip_metrics(const MotionSequence& m, const std::vector<LabelledPhone>& phones) {
  const std::size_t T = m.frames();
  if (T == 0 || m.fps <= 0) throw UserError("lip metrics: the motion has no frames");
  const int close = m.expression_index("mouthClose"), funnel = m.expression_index("mouthFunnel"), pucker = m.expression_index("mouthPucker");
  if (close < 0 || funnel < 0 || pucker < 0)
    throw UserError("lip metrics need the ARKit channels mouthClose, mouthFunnel, mouthPucker; this motion (head '" +
                    m.head_model + "') has none");
  const std::size_t E = m.num_expressions;
  std::vector<double> jaw(T), aperture(T), round(T);
  for (std::size_t k = 0; k < T; ++k) {
    jaw[k] = std::clamp(double(m.jaw_pose[3 * k]) / kLiveLinkJawOpenRadians, 0.0, 1.0);
    const double c = std::clamp(double(m.expression[k * E + static_cast<std::size_t>(close)]), 0.0, 1.0);
    aperture[k] = jaw[k] - c;
    round[k] = std::clamp(double(m.expression[k * E + static_cast<std::size_t>(funnel)]), 0.0, 1.0) +
               std::clamp(double(m.expression[k * E + static_cast<std::size_t>(pucker)]), 0.0, 1.0);
  }
  const double fps = m.fps;
  auto frames_in = [&](double s, double e) {
    std::vector<std::size_t> ks;
    const auto lo = static_cast<long long>(std::ceil(s * fps)), hi = static_cast<long long>(std::floor(e * fps));
    for (long long k = std::max(0LL, lo); k <= hi && k < static_cast<long long>(T); ++k) ks.push_back(static_cast<std::size_t>(k));
    if (ks.empty()) {
      const long long mid = std::llround(0.5 * (s + e) * fps);
      if (mid >= 0 && mid < static_cast<long long>(T)) ks.push_back(static_cast<std::size_t>(mid));
    }
    return ks;
  };
  LipMetrics r;
  std::vector<double> peaks, jaw_peaks;
  double rounded = 0, spread = 0, open = 0, closev = 0;
  int n_rounded = 0, n_spread = 0, n_open = 0, n_close = 0;
  std::vector<double> xs, ys;
  for (const auto& p : phones) {
    const PhoneClass c = phone_class(p.phone);
    const auto ks = frames_in(p.start, p.end);
    if (ks.empty()) continue;
    for (auto k : ks) {
      xs.push_back(aperture[k]);
      ys.push_back(target_of(c));
    }
    if (vowel(c)) {
      double peak = -1e9, jpeak = 0.0;
      for (auto k : ks) {
        peak = std::max(peak, aperture[k]);
        jpeak = std::max(jpeak, jaw[k]);
      }
      peaks.push_back(peak);
      jaw_peaks.push_back(jpeak);
    }
    for (auto k : ks) {
      if (c == PhoneClass::kMidRounded || c == PhoneClass::kCloseRounded) rounded += round[k], ++n_rounded;
      if (c == PhoneClass::kMidSpread || c == PhoneClass::kCloseSpread) spread += round[k], ++n_spread;
      if (c == PhoneClass::kOpen) open += jaw[k], ++n_open;
      if (c == PhoneClass::kCloseRounded || c == PhoneClass::kCloseSpread) closev += jaw[k], ++n_close;
    }
  }
  r.vowel_peak_median = median(peaks);
  r.jaw_open_peak_median = median(jaw_peaks);
  for (const auto& p : phones) {
    if (phone_class(p.phone) != PhoneClass::kBilabial) continue;
    const auto ks = frames_in(p.start - 0.03, p.end + 0.03);
    if (ks.empty()) continue;
    ++r.bilabials;
    double lowest = 1e9;
    for (auto k : ks) lowest = std::min(lowest, aperture[k]);
    if (r.vowel_peak_median > 1e-6 && lowest <= 0.25 * r.vowel_peak_median) ++r.closed;
  }
  r.bilabial_closure = r.bilabials ? double(r.closed) / r.bilabials : 0.0;
  const double eps = 1e-6;
  r.rounded_spread = n_rounded && n_spread ? (rounded / n_rounded + eps) / (spread / n_spread + eps) : 0.0;
  r.open_close = n_open && n_close ? (open / n_open + eps) / (closev / n_close + eps) : 0.0;
  // Pearson r
  if (xs.size() > 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) mx += xs[i], my += ys[i];
    mx /= double(xs.size());
    my /= double(xs.size());
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      sxy += (xs[i] - mx) * (ys[i] - my);
      sxx += (xs[i] - mx) * (xs[i] - mx);
      syy += (ys[i] - my) * (ys[i] - my);
    }
    r.aperture_r = sxx > 1e-12 && syy > 1e-12 ? sxy / std::sqrt(sxx * syy) : 0.0;
  }
  return r;
}

}  // namespace t2s
