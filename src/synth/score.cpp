#include "think2sing/synth/score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

constexpr int kMajor[7] = {0, 2, 4, 5, 7, 9, 11};
constexpr int kMinor[7] = {0, 2, 3, 5, 7, 8, 10};
constexpr int kMinMidi = 43, kMaxMidi = 69;  // G2..A4: the range the voice sings in tune

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool emphatic(Emotion e) { return e == Emotion::kJoyful || e == Emotion::kAngry || e == Emotion::kHopeful; }

}  // namespace

int scale_degree_midi(const Score& s, int base_midi, int degree) {
  const int* scale = s.minor ? kMinor : kMajor;
  const int octave = static_cast<int>(std::floor(degree / 7.0));
  return base_midi + scale[degree - 7 * octave] + 12 * octave;
}

std::vector<std::string> lyric_words(const std::string& line) {
  std::vector<std::string> words;
  std::string cur;
  for (char c : line) {
    char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if ((l >= 'a' && l <= 'z') || (l == '\'' && !cur.empty())) {
      cur += l;
    } else if (!cur.empty()) {
      words.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) words.push_back(cur);
  return words;
}

std::vector<TimedPhone> score_phones(const Score& score, const ScoreTiming& timing) {
  std::vector<SungNote> notes;
  for (const TimedNote& n : timing.notes) {
    SungNote sn{n.start, n.end, {}, n.line, n.word};
    for (const auto& p : score.lines[n.line].words[n.word].syllables[n.syllable].phones) sn.phones.push_back(phone_of_arpabet(p));
    notes.push_back(std::move(sn));
  }
  return time_sung_notes(notes);
}

ScoreTiming score_timing(const Score& s) {
  ScoreTiming t;
  const double beat = s.beat_seconds();
  double now = s.lead_in;  // in beats
  for (std::size_t l = 0; l < s.lines.size(); ++l) {
    const auto& line = s.lines[l];
    for (std::size_t w = 0; w < line.words.size(); ++w) {
      for (std::size_t y = 0; y < line.words[w].syllables.size(); ++y) {
        const auto& syl = line.words[w].syllables[y];
        t.notes.push_back({now * beat, (now + syl.beats) * beat, syl.midi, static_cast<int>(l), static_cast<int>(w), static_cast<int>(y)});
        now += syl.beats;
      }
    }
    if (l + 1 < s.lines.size()) now += line.rest_after;
  }
  now += s.tail;
  t.duration = now * beat;
  for (int b = 0; b * beat < t.duration - 1e-9; ++b) t.beat_times.push_back(b * beat);
  return t;
}

TimedLyrics score_lyrics(const Score& s) {
  TimedLyrics lyrics;
  lyrics.format = LyricsFormat::kLrc;
  lyrics.tags["ti"] = s.id;
  lyrics.tags["by"] = "think2sing synth";
  auto timing = score_timing(s);
  for (std::size_t l = 0; l < s.lines.size(); ++l) {
    LyricLine line;
    line.text = s.lines[l].text;
    for (std::size_t w = 0; w < s.lines[l].words.size(); ++w) {
      LyricWord word;
      word.text = s.lines[l].words[w].text;
      for (const auto& n : timing.notes) {
        if (n.line != static_cast<int>(l) || n.word != static_cast<int>(w)) continue;
        if (word.start < 0) word.start = n.start;
        word.end = n.end;
      }
      line.words.push_back(word);
    }
    line.start = line.words.front().start;
    line.end = line.words.back().end;
    lyrics.lines.push_back(std::move(line));
  }
  return lyrics;
}

std::string festival_score_xml(const Score& s) {
  std::string x =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE SINGING PUBLIC \"-//SINGING//DTD SINGING mark up//EN\" \"Singing.v0_1.dtd\" []>\n";
  x += "<SINGING BPM=\"" + format_number(festival_bpm(s.bpm)) + "\">\n";
  if (s.lead_in > 0) x += "<REST BEATS=\"" + format_number(s.lead_in) + "\"></REST>\n";
  for (std::size_t l = 0; l < s.lines.size(); ++l) {
    for (const auto& w : s.lines[l].words) {
      std::string beats, notes;
      for (const auto& syl : w.syllables) {
        beats += (beats.empty() ? "" : ",") + format_number(syl.beats);
        notes += (notes.empty() ? "" : ",") + festival_note_name(syl.midi);
      }
      x += "<DURATION BEATS=\"" + beats + "\"><PITCH NOTE=\"" + notes + "\">" + w.text + "</PITCH></DURATION>\n";
    }
    if (l + 1 < s.lines.size() && s.lines[l].rest_after > 0) {
      x += "<REST BEATS=\"" + format_number(s.lines[l].rest_after) + "\"></REST>\n";
    }
  }
  // The tail is accompaniment only; Festival's audio simply ends after the last note.
  return x + "</SINGING>\n";
}

Score compose_score(const std::string& id, const std::vector<std::pair<std::string, Emotion>>& lines,
                    const std::map<std::string, Pronunciation>& lexicon, const ScoreStyle& style, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Score s;
  s.id = id;
  s.bpm = std::round(style.bpm_min + (style.bpm_max - style.bpm_min) * u01(rng));
  s.beats_per_bar = u01(rng) < 0.3 ? 3 : 4;
  int sad_lines = 0;
  for (const auto& l : lines) sad_lines += (l.second == Emotion::kSad || l.second == Emotion::kTender);
  s.minor = u01(rng) < (sad_lines * 2 > static_cast<int>(lines.size()) ? 0.75 : 0.25);
  s.tonic_midi = 48 + static_cast<int>(u01(rng) * 6) + style.transpose;  // C3..F3 + the singer's range
  // An instrumental intro of one to four bars and an outro of one or two, as a band plays them.
  s.lead_in = s.beats_per_bar * (1 + static_cast<int>(u01(rng) * 4));
  s.tail = s.beats_per_bar * (1 + static_cast<int>(u01(rng) * 2));
  // Beat units: fast songs use longer notes per syllable so that syllables stay singable.
  const double unit = s.bpm > 130 ? 1.0 : s.bpm < 80 ? 0.5 : (u01(rng) < 0.5 ? 0.5 : 1.0);
  for (std::size_t li = 0; li < lines.size(); ++li) {
    ScoreLine line;
    line.text = lines[li].first;
    line.emotion = lines[li].second;
    for (const auto& w : lyric_words(line.text)) {
      auto it = lexicon.find(w);
      if (it == lexicon.end()) throw InternalError("compose_score: no pronunciation for '" + w + "'");
      ScoreWord word;
      word.text = w;
      for (const auto& syl : it->second.syllables) word.syllables.push_back({60, unit, syl.phones, syl.stressed});
      line.words.push_back(std::move(word));
    }
    std::vector<ScoreSyllable*> syls;
    for (auto& w : line.words)
      for (auto& y : w.syllables) syls.push_back(&y);
    if (syls.empty()) continue;
    const int n = static_cast<int>(syls.size());
    // Rhythm: stressed syllables sometimes lengthened, unstressed sometimes shortened; the last held.
    for (int i = 0; i < n; ++i) {
      double r = u01(rng);
      double b = unit;
      if (syls[i]->stressed && r < 0.35) b = unit * 2;
      else if (!syls[i]->stressed && r < 0.2 && unit >= 1.0) b = unit * 0.5;
      else if (r > 0.92) b = unit * 1.5;
      syls[i]->beats = b;
    }
    syls.back()->beats = std::max(2.0, unit * 4) * (u01(rng) < 0.5 ? 1.0 : 0.75);
    // Melody: an arc from a low start up to a peak and down to a cadence, with steps and leaps.
    const int start = static_cast<int>(u01(rng) * 3);               // tonic, 2nd or 3rd
    const int peak = 4 + static_cast<int>(u01(rng) * 3) + (emphatic(line.emotion) ? 2 : 0);
    const int end = (li + 1 == lines.size() || u01(rng) < 0.5) ? 0 : 4;
    const double peak_at = 0.45 + 0.3 * u01(rng);
    int prev = start;
    for (int i = 0; i < n; ++i) {
      double x = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      double target = x < peak_at ? start + (peak - start) * (x / peak_at) : peak + (end - peak) * ((x - peak_at) / (1.0 - peak_at));
      int deg = static_cast<int>(std::lround(target + (u01(rng) - 0.5) * 1.4));
      if (i > 0 && std::abs(deg - prev) > 4 && u01(rng) < 0.5) deg = prev + (deg > prev ? 2 : -2);
      if (i + 1 == n) deg = end;
      syls[i]->midi = scale_degree_midi(s, s.tonic_midi, deg);
      prev = deg;
    }
    // Keep the line inside the voice's comfortable range (Festival's kal voice loses its pitch
    // above about A4): move the whole line by octaves, then fold any note still outside.
    int lo = 1000, hi = -1000;
    for (auto* y : syls) lo = std::min(lo, y->midi), hi = std::max(hi, y->midi);
    while (hi > kMaxMidi && lo - 12 >= kMinMidi) lo -= 12, hi -= 12, std::for_each(syls.begin(), syls.end(), [](auto* y) { y->midi -= 12; });
    while (lo < kMinMidi && hi + 12 <= kMaxMidi) lo += 12, hi += 12, std::for_each(syls.begin(), syls.end(), [](auto* y) { y->midi += 12; });
    for (auto* y : syls) {
      while (y->midi > kMaxMidi) y->midi -= 12;
      while (y->midi < kMinMidi) y->midi += 12;
    }
    // Rest: up to the next bar line, between half a beat and two beats.
    double beats = 0.0;
    for (auto* y : syls) beats += y->beats;
    double to_bar = std::fmod(s.beats_per_bar - std::fmod(beats, s.beats_per_bar), s.beats_per_bar);
    line.rest_after = std::clamp(to_bar, 0.5, 2.0);
    s.lines.push_back(std::move(line));
  }
  // Most songs have an instrumental bridge of one or two more bars after a line in the middle third.
  if (s.lines.size() >= 3 && u01(rng) < 0.6) {
    const std::size_t third = s.lines.size() / 3;
    const std::size_t at = third + static_cast<std::size_t>(u01(rng) * static_cast<double>(std::max<std::size_t>(1, third)));
    s.lines[std::min(at, s.lines.size() - 2)].rest_after += s.beats_per_bar * (1 + static_cast<int>(u01(rng) * 2));
  }
  return s;
}

}  // namespace t2s
