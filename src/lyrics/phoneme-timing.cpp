#include "think2sing/lyrics/phoneme-timing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "think2sing/lyrics/syllables.h"

namespace t2s {
namespace {

struct Syllable {
  std::vector<Phone> onset, coda;
  Phone nucleus;
  bool has_nucleus = false;
  bool known = true;
  int word = 0;
  double weight(const PhonemeTimingConfig& c) const {
    return 1.0 + c.consonant_weight * static_cast<double>(onset.size() + coda.size());
  }
};

// Japanese is sung a mora to a note: a long vowel is two morae, the moraic nasal (an n before a
// consonant or at the word's end) one. The geminate (espeak-ng's h before a consonant) is a short
// closure, not a note: the next consonant, closing the syllable before. Returns the phones with
// the morae's nuclei marked.
std::vector<std::pair<Phone, bool>> nuclei_of(const std::vector<Phone>& phones, bool mora_timed) {
  std::vector<std::pair<Phone, bool>> out;
  const std::string kLong = "\xCB\x90";  // U+02D0 length mark
  for (std::size_t i = 0; i < phones.size(); ++i) {
    Phone p = phones[i];
    if (!mora_timed) {
      out.emplace_back(p, p.vowel);
      continue;
    }
    const bool next_consonant = i + 1 == phones.size() || !phones[i + 1].vowel;
    const bool after_vowel = i > 0 && phones[i - 1].vowel;
    const auto at = p.ipa.find(kLong);
    if (p.vowel && at != std::string::npos) {
      p.ipa.erase(at, kLong.size());
      out.emplace_back(p, true);
      out.emplace_back(p, true);
    } else if (p.ipa == "n" && after_vowel && next_consonant) {
      out.emplace_back(p, true);
    } else if (p.ipa == "h" && after_vowel && i + 1 < phones.size() && !phones[i + 1].vowel) {
      out.emplace_back(phones[i + 1], false);  // the geminate: the next consonant, closing the syllable before
    } else {
      out.emplace_back(p, p.vowel);
    }
  }
  return out;
}

// A word's phones into syllables: one per nucleus (a vowel, or a mora of Japanese); of the
// consonants between two nuclei the last opens the next syllable, the others close the previous
// one. A word without a nucleus is one syllable whose last consonant is held as its nucleus. An
// unknown word: its counted syllables, empty.
std::vector<Syllable> syllabify(const WordPhones& w, int word, bool mora_timed) {
  std::vector<Syllable> out;
  if (!w.known) {
    const int n = std::max(1, count_word_syllables(w.word));
    for (int i = 0; i < n; ++i) {
      Syllable s;
      s.known = false;
      s.word = word;
      out.push_back(s);
    }
    return out;
  }
  const auto units = nuclei_of(w.phones, mora_timed);
  std::vector<std::size_t> nuclei;
  for (std::size_t i = 0; i < units.size(); ++i)
    if (units[i].second) nuclei.push_back(i);
  if (nuclei.empty()) {
    Syllable s;
    s.word = word;
    for (std::size_t i = 0; i + 1 < units.size(); ++i) s.onset.push_back(units[i].first);
    s.nucleus = units.back().first;
    s.has_nucleus = true;
    out.push_back(s);
    return out;
  }
  for (std::size_t k = 0; k < nuclei.size(); ++k) {
    Syllable s;
    s.word = word;
    s.nucleus = units[nuclei[k]].first;
    s.has_nucleus = true;
    const std::size_t prev = k == 0 ? 0 : nuclei[k - 1] + 1;
    // onset: word-initial consonants for the first, the last consonant before the nucleus otherwise
    const std::size_t onset_begin = k == 0 ? 0 : (nuclei[k] > prev ? nuclei[k] - 1 : nuclei[k]);
    for (std::size_t i = onset_begin; i < nuclei[k]; ++i) s.onset.push_back(units[i].first);
    if (k > 0)
      for (std::size_t i = prev; i < onset_begin; ++i) out.back().coda.push_back(units[i].first);
    out.push_back(s);
  }
  for (std::size_t i = nuclei.back() + 1; i < units.size(); ++i) out.back().coda.push_back(units[i].first);
  return out;
}

double semitones(float hz) { return 12.0 * std::log2(std::max(1.0f, hz) / 440.0f); }

// The median of the voiced hops' pitch (semitones) in [lo, hi), or NaN when fewer than half are voiced.
double median_pitch(const std::vector<HopFeature>& hops, std::ptrdiff_t lo, std::ptrdiff_t hi) {
  std::vector<double> st;
  for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, lo); j < hi && j < static_cast<std::ptrdiff_t>(hops.size()); ++j) {
    const HopFeature& h = hops[static_cast<std::size_t>(j)];
    if (h.f0_hz > 0.0f && h.voicing > 0.3f) st.push_back(semitones(h.f0_hz));
  }
  if (st.size() * 2 < static_cast<std::size_t>(hi - lo)) return std::nan("");
  std::nth_element(st.begin(), st.begin() + static_cast<std::ptrdiff_t>(st.size() / 2), st.end());
  return st[st.size() / 2];
}

// Per hop, in [0, ~1.6]: how much a note boundary (a new syllable) looks to start here: a loudness
// dip under both sides' maxima (a consonant), a step between the median pitches before and after
// (a new note; medians over 80 ms, so vibrato and octave slips of the tracker do not count), a
// voicing gap inside a dip, and an onset.
std::vector<double> boundary_strength(const std::vector<HopFeature>& hops) {
  const std::size_t n = hops.size();
  std::vector<double> s(n, 0.0);
  if (n == 0) return s;
  std::vector<float> sorted;
  for (const auto& h : hops) sorted.push_back(h.onset_strength);
  const auto q = static_cast<std::ptrdiff_t>(0.95 * double(n - 1));
  std::nth_element(sorted.begin(), sorted.begin() + q, sorted.end());
  const double onset_ref = std::max(1e-6f, sorted[static_cast<std::size_t>(q)]);
  auto voiced = [&](std::size_t i) { return hops[i].f0_hz > 0.0f && hops[i].voicing > 0.3f; };
  constexpr std::ptrdiff_t kPeak = 8, kNear = 2, kFar = 10;  // hops: +-80 ms for the dip; pitch medians over [2, 10) hops each side
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<std::ptrdiff_t>(i);
    float left = hops[i].loudness_dbfs, right = hops[i].loudness_dbfs;
    for (std::ptrdiff_t j = 1; j <= kPeak; ++j) {
      if (ii - j >= 0) left = std::max(left, hops[static_cast<std::size_t>(ii - j)].loudness_dbfs);
      if (ii + j < static_cast<std::ptrdiff_t>(n)) right = std::max(right, hops[static_cast<std::size_t>(ii + j)].loudness_dbfs);
    }
    const double dip = std::clamp((std::min(left, right) - hops[i].loudness_dbfs) / 12.0, 0.0, 1.0);
    double pitch = 0.0;
    const double before = median_pitch(hops, ii - kFar, ii - kNear), after = median_pitch(hops, ii + kNear, ii + kFar);
    if (!std::isnan(before) && !std::isnan(after)) {
      const double step = std::abs(after - before);
      if (step < 9.0) pitch = std::clamp((step - 0.6) / 1.4, 0.0, 1.0);  // an octave slip is the tracker's, not the singer's
    }
    const double gap = !voiced(i) && dip > 0.25 ? 1.0 : 0.0;
    s[i] = 0.6 * dip + 0.5 * pitch + 0.15 * std::min(1.0, hops[i].onset_strength / onset_ref) + 0.3 * gap;
  }
  return s;
}

// The interval's voiced part [first, last voiced hop], or the interval itself when it has none
// or when trimming would keep less than half of it.
std::pair<double, double> voiced_part(double a, double b, const std::vector<HopFeature>& hops) {
  const auto lo = static_cast<std::size_t>(std::max(0.0, std::ceil(a / kHopSeconds)));
  const auto hi = std::min(hops.size(), static_cast<std::size_t>(std::max(0.0, std::floor(b / kHopSeconds))) + 1);
  std::size_t first = hi, last = lo;
  for (std::size_t i = lo; i < hi; ++i) {
    if (hops[i].f0_hz > 0.0f && hops[i].voicing > 0.3f) {
      if (first == hi) first = i;
      last = i;
    }
  }
  if (first == hi) return {a, b};
  const double s = std::max(a, double(first) * kHopSeconds - 0.05), e = std::min(b, double(last + 1) * kHopSeconds + 0.03);
  if (e - s < 0.5 * (b - a) && b - a < 1.0) return {a, b};
  return {s, e};
}

// N + 1 boundaries from a to b for syllables of the given weights: the inner ones at hops that
// maximise boundary strength minus prior_weight x sum of squared log ratios of each syllable's
// length to its expected share.
std::vector<double> place_syllables(const std::vector<double>& weights, double a, double b,
                                    const std::vector<double>& strength, const PhonemeTimingConfig& c) {
  const std::size_t N = weights.size();
  std::vector<double> out{a};
  if (N == 0) return out;
  if (N == 1 || b - a < double(N) * c.min_syllable_s) {
    double total = 0.0;
    for (double w : weights) total += w;
    double t = a;
    for (std::size_t i = 0; i < N; ++i) out.push_back(t += (b - a) * weights[i] / total);
    out.back() = b;
    return out;
  }
  // candidates: every hop inside (a, b), or every stride-th when the table would pass kMaxCells (a line
  // of thousands of syllables: plain lyrics without line breaks)
  constexpr double kMaxCells = 4e6;
  const double hops_inside = (b - a) / kHopSeconds;
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::ceil(double(N + 1) * hops_inside / kMaxCells)));
  std::vector<double> cand{a};
  std::vector<double> cs{0.0};
  for (auto h = static_cast<std::size_t>(std::ceil(a / kHopSeconds)); double(h) * kHopSeconds < b; h += stride) {
    const double t = double(h) * kHopSeconds;
    if (t <= a + 1e-9) continue;
    cand.push_back(t);
    cs.push_back(h < strength.size() ? strength[h] : 0.0);
  }
  cand.push_back(b);
  cs.push_back(0.0);
  const std::size_t K = cand.size();
  double total = 0.0;
  for (double w : weights) total += w;
  std::vector<double> expected(N);
  for (std::size_t i = 0; i < N; ++i) expected[i] = (b - a) * weights[i] / total;
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  // best[i][k]: the best score with syllables 0..i-1 placed and boundary i at candidate k
  std::vector<std::vector<double>> best(N + 1, std::vector<double>(K, kNone));
  std::vector<std::vector<std::size_t>> from(N + 1, std::vector<std::size_t>(K, 0));
  best[0][0] = 0.0;
  for (std::size_t i = 1; i <= N; ++i) {
    const std::size_t k_lo = i == N ? K - 1 : 1, k_hi = i == N ? K - 1 : K - 2;
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      const double longest = std::max(4.0 * expected[i - 1], 1.5);  // a syllable holds at most this long
      for (std::size_t j = k; j-- > 0;) {
        const double d = cand[k] - cand[j];
        if (d > longest) break;
        if (d < c.min_syllable_s || best[i - 1][j] == kNone) continue;
        const double r = std::log(d / expected[i - 1]);
        const double score = best[i - 1][j] - c.prior_weight * r * r + (i < N ? cs[k] : 0.0);
        if (score > best[i][k]) {
          best[i][k] = score;
          from[i][k] = j;
        }
      }
    }
  }
  if (best[N][K - 1] == kNone) {  // no placement within the limits: shares by weight
    PhonemeTimingConfig proportional = c;
    proportional.min_syllable_s = std::numeric_limits<double>::infinity();
    return place_syllables(weights, a, b, strength, proportional);
  }
  std::vector<double> rev{b};
  std::size_t k = K - 1;
  for (std::size_t i = N; i > 0; --i) {
    k = from[i][k];
    rev.push_back(cand[k]);
  }
  return std::vector<double>(rev.rbegin(), rev.rend());
}

// The phones of one syllable over [s, e]: onset consonants from s (around it when `centred`),
// the vowel holding the note, coda consonants before e.
void emit_syllable(const Syllable& syl, double s, double e, bool centred, int line, const PhonemeTimingConfig& c,
                   std::vector<TimedPhone>& out) {
  if (!syl.known || e <= s) return;
  const double len = e - s;
  const std::size_t nc = syl.onset.size() + syl.coda.size();
  const double each = nc ? std::min(c.consonant_s, c.consonant_share * len / double(nc)) : 0.0;
  double t = s;
  if (centred && !syl.onset.empty() && !out.empty()) {
    // the consonants start half their block before the boundary, taken from the previous vowel
    const double back = 0.5 * each * double(syl.onset.size());
    const double limit = out.back().start + 0.5 * (out.back().end - out.back().start);
    t = std::max(limit, s - back);
    out.back().end = std::min(out.back().end, t);
  }
  auto push = [&](const Phone& p, double a, double b) {
    if (b > a) out.push_back({a, b, p.ipa, p.viseme, p.vowel, line, syl.word});
  };
  for (const auto& p : syl.onset) {
    push(p, t, t + each);
    t += each;
  }
  const double coda_start = e - each * double(syl.coda.size());
  if (syl.has_nucleus) push(syl.nucleus, t, std::max(t, coda_start));
  double u = std::max(t, coda_start);
  for (const auto& p : syl.coda) {
    push(p, u, u + each);
    u += each;
  }
}

// Syllables sung over [a, b]: placed on its notes, then each one's phones emitted.
void sing_syllables(const std::vector<Syllable>& syl, double a, double b, const std::vector<double>& strength, int line,
                    const PhonemeTimingConfig& c, std::vector<TimedPhone>& out) {
  std::vector<double> weights;
  for (const auto& s : syl) weights.push_back(s.weight(c));
  const std::vector<double> bounds = place_syllables(weights, a, b, strength, c);
  for (std::size_t k = 0; k < syl.size(); ++k) emit_syllable(syl[k], bounds[k], bounds[k + 1], k > 0, line, c, out);
}

}  // namespace

std::vector<TimedPhone> time_sung_notes(const std::vector<SungNote>& notes, const PhonemeTimingConfig& config) {
  std::vector<TimedPhone> out;
  for (const SungNote& n : notes) {
    if (n.end <= n.start) continue;
    Syllable syl;
    syl.word = n.word;
    for (const Phone& p : n.phones) {
      if (p.ipa.empty()) continue;
      if (!syl.has_nucleus && p.vowel) {
        syl.nucleus = p;
        syl.has_nucleus = true;
      } else {
        (syl.has_nucleus ? syl.coda : syl.onset).push_back(p);
      }
    }
    if (!syl.has_nucleus && !syl.onset.empty()) {  // no vowel: its last consonant is held
      syl.nucleus = syl.onset.back();
      syl.onset.pop_back();
      syl.has_nucleus = true;
    }
    if (!syl.has_nucleus) continue;
    // a note right after another (legato) takes its onset consonants from the vowel before
    const bool centred = !out.empty() && n.start - out.back().end < 0.02;
    emit_syllable(syl, n.start, n.end, centred, n.line, config, out);
  }
  std::stable_sort(out.begin(), out.end(), [](const TimedPhone& x, const TimedPhone& y) { return x.start < y.start; });
  return out;
}

PhonemeTrack time_phonemes(const std::vector<LyricLine>& lines, std::string_view language,
                           const std::vector<HopFeature>& hops, const PhonemeTimingConfig& config) {
  PhonemeTrack track;
  const std::vector<double> strength = boundary_strength(hops);
  std::set<std::string> seen_unknown;
  const bool mora_timed = language == "ja";
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const LyricLine& line = lines[li];
    if (line.start < 0.0 || line.end <= line.start) continue;
    const int L = static_cast<int>(li);
    const std::vector<WordPhones> words = phonemize_line(line.text, language);
    for (const auto& w : words)
      if (!w.known && seen_unknown.insert(w.word).second) track.unknown_words.push_back(w.word);
    // word times, when every word of the line has them and they match the G2P's words
    const bool word_timed = !line.words.empty() && line.words.size() == words.size() &&
                            std::all_of(line.words.begin(), line.words.end(), [](const LyricWord& w) { return w.start >= 0; });
    if (word_timed) {
      for (std::size_t wi = 0; wi < words.size(); ++wi) {
        const double ws = line.words[wi].start;
        double we = line.words[wi].end >= 0 ? line.words[wi].end
                    : wi + 1 < words.size() ? line.words[wi + 1].start : line.end;
        if (we <= ws) continue;
        we = std::max(ws + 0.05, voiced_part(ws, we, hops).second);
        sing_syllables(syllabify(words[wi], static_cast<int>(wi), mora_timed), ws, we, strength, L, config, track.phones);
      }
      continue;
    }
    std::vector<Syllable> syl;
    for (std::size_t wi = 0; wi < words.size(); ++wi) {
      auto s = syllabify(words[wi], static_cast<int>(wi), mora_timed);
      syl.insert(syl.end(), s.begin(), s.end());
    }
    if (syl.empty()) continue;
    const auto [a, b] = voiced_part(line.start, line.end, hops);
    sing_syllables(syl, a, b, strength, L, config, track.phones);
  }
  std::stable_sort(track.phones.begin(), track.phones.end(), [](const TimedPhone& x, const TimedPhone& y) { return x.start < y.start; });
  return track;
}

}  // namespace t2s
