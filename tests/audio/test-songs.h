#pragma once
// Test inputs rendered at test time: songs sung by Festival (`text2wave -mode singing`) from
// scores whose notes, line starts and syllables are the ground truth, and synthetic click tracks.
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "think2sing/audio/pitch-tracker.h"

namespace t2s::test_songs {

struct ScoreWord {
  std::string text;
  std::vector<std::string> notes;  // one note per syllable, e.g. {"G4", "E4"}
  std::vector<double> beats;       // one duration per note
};

struct ScoreLine {
  std::vector<ScoreWord> words;
  double rest_after = 1.0;  // beats of rest after the line
};

struct Score {
  std::string name;
  double bpm = 100.0;
  double lead_in = 1.0;  // beats of rest before the first line
  std::vector<ScoreLine> lines;
};

struct ScoreNote {
  double start = 0.0, end = 0.0;  // seconds
  int midi = 0;
};

// Festival's singing mode (singing-mode.scm) plays a beat as 50 / BPM seconds, not 60 / BPM,
// and names notes an octave low: its "A5" is 440 Hz, so NOTE="C4" sounds at MIDI 48.
inline double festival_beat_seconds(double bpm) { return 50.0 / bpm; }
inline int festival_note_midi(const std::string& name) {
  int midi = 0;
  if (!parse_note_name(name.c_str(), &midi)) return -1;
  return midi - 12;
}

struct ScoreTruth {
  std::vector<double> line_starts;   // seconds
  std::vector<double> line_ends;     // seconds (end of the last note)
  std::vector<int> line_syllables;   // notes per line
  std::vector<double> line_sung_s;   // seconds of notes per line
  std::vector<std::string> line_text;
  std::vector<ScoreNote> notes;
};

inline ScoreTruth score_truth(const Score& score) {
  ScoreTruth t;
  const double beat = festival_beat_seconds(score.bpm);
  double now = score.lead_in * beat;
  for (const auto& line : score.lines) {
    t.line_starts.push_back(now);
    int syllables = 0;
    double sung = 0.0;
    std::string text;
    for (const auto& w : line.words) {
      for (std::size_t i = 0; i < w.notes.size(); ++i) {
        t.notes.push_back({now, now + w.beats[i] * beat, festival_note_midi(w.notes[i])});
        now += w.beats[i] * beat;
        sung += w.beats[i] * beat;
        ++syllables;
      }
      text += (text.empty() ? "" : " ") + w.text;
    }
    t.line_ends.push_back(now);
    t.line_syllables.push_back(syllables);
    t.line_sung_s.push_back(sung);
    t.line_text.push_back(text);
    now += line.rest_after * beat;
  }
  return t;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

inline std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

inline std::string score_xml(const Score& score) {
  std::string x =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE SINGING PUBLIC \"-//SINGING//DTD SINGING mark up//EN\" "
      "\"Singing.v0_1.dtd\" []>\n<SINGING BPM=\"" + std::to_string(score.bpm) + "\">\n";
  if (score.lead_in > 0) x += "<REST BEATS=\"" + std::to_string(score.lead_in) + "\"></REST>\n";
  for (const auto& line : score.lines) {
    for (const auto& w : line.words) {
      x += "<DURATION BEATS=\"" + join(w.beats) + "\"><PITCH NOTE=\"" + join(w.notes) + "\">" + w.text +
           "</PITCH></DURATION>\n";
    }
    if (line.rest_after > 0) x += "<REST BEATS=\"" + std::to_string(line.rest_after) + "\"></REST>\n";
  }
  return x + "</SINGING>\n";
}

// Renders the score with Festival into `dir/NAME.wav` (once per process and score).
// A scratch folder of this process under the build's test-work folder, removed when the process
// ends: ctest runs tests in parallel processes that would otherwise overwrite each other's songs.
inline std::filesystem::path process_work_dir(const std::string& name) {
  struct Dir {
    std::filesystem::path path;
    explicit Dir(std::filesystem::path p) : path(std::move(p)) { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static Dir dir(std::filesystem::path(T2S_TEST_WORK) / (name + "-" + std::to_string(::getpid())));
  return dir.path;
}

// ctest runs tests in parallel processes that share `dir`: each renders under its own temporary
// names and renames onto the final ones, so a reader never sees a half-written file.
inline std::filesystem::path render_score(const Score& score, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::string tag = ".tmp-" + std::to_string(::getpid());
  const auto xml = dir / (score.name + ".xml");
  const auto wav = dir / (score.name + ".wav");
  const auto xml_tmp = dir / (score.name + tag + ".xml");
  const auto wav_tmp = dir / (score.name + tag + ".wav");
  {
    FILE* f = std::fopen(xml_tmp.c_str(), "w");
    if (!f) return {};
    const std::string text = score_xml(score);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const std::string cmd = "text2wave -mode singing '" + xml_tmp.string() + "' -o '" + wav_tmp.string() + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return {};
  std::filesystem::rename(xml_tmp, xml);
  std::filesystem::rename(wav_tmp, wav);
  return wav;
}

// Plain-text lyrics of a score: one line per score line.
inline std::string score_lyrics(const Score& score) {
  std::string out;
  for (const auto& l : score_truth(score).line_text) out += l + "\n";
  return out;
}

// Helper to write a word sung on one note per syllable.
inline ScoreWord w(std::string text, std::vector<std::string> notes, std::vector<double> beats) {
  return {std::move(text), std::move(notes), std::move(beats)};
}

// "Twinkle, twinkle, little star" (two verses' worth of lines), one beat per syllable.
inline Score twinkle_score() {
  Score s;
  s.name = "twinkle";
  s.bpm = 110;
  auto line = [](std::vector<std::pair<std::string, std::vector<std::string>>> words, double last_beats,
                 double rest) {
    ScoreLine l;
    for (std::size_t i = 0; i < words.size(); ++i) {
      std::vector<double> beats(words[i].second.size(), 1.0);
      if (i + 1 == words.size()) beats.back() = last_beats;
      l.words.push_back(w(words[i].first, words[i].second, beats));
    }
    l.rest_after = rest;
    return l;
  };
  s.lines = {
      line({{"twinkle", {"C4", "C4"}}, {"twinkle", {"G4", "G4"}}, {"little", {"A4", "A4"}}, {"star", {"G4"}}}, 2, 1),
      line({{"how", {"F4"}}, {"I", {"F4"}}, {"wonder", {"E4", "E4"}}, {"what", {"D4"}}, {"you", {"D4"}}, {"are", {"C4"}}},
           2, 1.5),
      line({{"up", {"G4"}}, {"above", {"G4", "F4"}}, {"the", {"F4"}}, {"world", {"E4"}}, {"so", {"E4"}}, {"high", {"D4"}}},
           2, 1),
      line({{"like", {"G4"}}, {"a", {"G4"}}, {"diamond", {"F4", "F4"}}, {"in", {"E4"}}, {"the", {"E4"}}, {"sky", {"D4"}}},
           2, 1.5),
      line({{"twinkle", {"C4", "C4"}}, {"twinkle", {"G4", "G4"}}, {"little", {"A4", "A4"}}, {"star", {"G4"}}}, 2, 1),
      line({{"how", {"F4"}}, {"I", {"F4"}}, {"wonder", {"E4", "E4"}}, {"what", {"D4"}}, {"you", {"D4"}}, {"are", {"C4"}}},
           2, 1),
  };
  return s;
}

// A faster song with varied line lengths and note values.
inline Score river_score() {
  Score s;
  s.name = "river";
  s.bpm = 132;
  ScoreLine l1;
  l1.words = {w("down", {"E4"}, {1}), w("by", {"G4"}, {1}), w("the", {"A4"}, {0.5}), w("river", {"B4", "A4"}, {1, 1}),
              w("side", {"G4"}, {2.5})};
  l1.rest_after = 1.5;
  ScoreLine l2;
  l2.words = {w("we", {"D4"}, {0.5}), w("will", {"E4"}, {0.5}), w("wait", {"G4"}, {1}), w("for", {"E4"}, {0.5}),
              w("the", {"D4"}, {0.5}), w("morning", {"E4", "D4"}, {1, 1}), w("tide", {"C4"}, {3})};
  l2.rest_after = 2;
  ScoreLine l3;
  l3.words = {w("sing", {"C5"}, {2}), w("along", {"B4", "A4"}, {1, 2})};
  l3.rest_after = 1.5;
  ScoreLine l4;
  l4.words = {w("and", {"G4"}, {0.5}), w("the", {"G4"}, {0.5}), w("water", {"A4", "G4"}, {1, 1}),
              w("carries", {"E4", "D4"}, {1, 1}), w("every", {"E4", "G4"}, {0.5, 0.5}), w("song", {"A4"}, {2}),
              w("away", {"G4", "E4"}, {1, 3})};
  l4.rest_after = 1.5;
  ScoreLine l5;
  l5.words = {w("home", {"D4"}, {2}), w("again", {"E4", "C4"}, {1, 3})};
  l5.rest_after = 1;
  s.lines = {l1, l2, l3, l4, l5};
  return s;
}

// Reads one of Festival's example scores (DURATION/PITCH/REST elements, one word per
// DURATION); a REST ends a line. The file's lead-in is none. Returns an empty score on failure.
inline Score read_festival_score(const std::filesystem::path& path, const std::string& name) {
  Score s;
  s.name = name;
  s.lead_in = 0.0;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return s;
  std::string x;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) x.append(buf, n);
  std::fclose(f);
  auto attr = [](const std::string& tag, const std::string& key) {
    const auto at = tag.find(key + "=\"");
    if (at == std::string::npos) return std::string();
    const auto start = at + key.size() + 2;
    return tag.substr(start, tag.find('"', start) - start);
  };
  auto split = [](const std::string& v) {
    std::vector<std::string> out;
    std::size_t from = 0;
    for (std::size_t comma; (comma = v.find(',', from)) != std::string::npos; from = comma + 1) {
      out.push_back(v.substr(from, comma - from));
    }
    out.push_back(v.substr(from));
    return out;
  };
  const std::string bpm = attr(x.substr(x.find("<SINGING")), "BPM");
  s.bpm = bpm.empty() ? 120.0 : std::stod(bpm);
  ScoreLine line;
  for (std::size_t pos = 0;;) {
    const auto d = x.find("<DURATION", pos), r = x.find("<REST", pos);
    if (d == std::string::npos && r == std::string::npos) break;
    if (r < d) {
      line.rest_after = std::stod(attr(x.substr(r, x.find('>', r) - r), "BEATS"));
      if (!line.words.empty()) s.lines.push_back(line);
      line = ScoreLine{};
      pos = x.find('>', r);
      continue;
    }
    const std::string dtag = x.substr(d, x.find('>', d) - d);
    const auto p = x.find("<PITCH", d);
    const auto pend = x.find('>', p);
    const std::string ptag = x.substr(p, pend - p);
    const auto close = x.find("</PITCH>", pend);
    std::vector<double> beats;
    for (const auto& b : split(attr(dtag, "BEATS"))) beats.push_back(std::stod(b));
    line.words.push_back(w(x.substr(pend + 1, close - pend - 1), split(attr(ptag, "NOTE")), beats));
    pos = close;
  }
  if (!line.words.empty()) {
    line.rest_after = 0.0;
    s.lines.push_back(line);
  }
  return s;
}

// Writes a click track: a short decaying 1 kHz burst with a noise transient on every beat,
// accented on beat 1 of 4, starting at `first_beat_s`. Returns the beat times.
inline std::vector<double> write_click_track(const std::filesystem::path& path, double bpm, double seconds,
                                             int sample_rate = 44100, double first_beat_s = 0.5) {
  std::vector<float> x(static_cast<std::size_t>(seconds * sample_rate), 0.0f);
  std::vector<double> beats;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  const double period = 60.0 / bpm;
  for (int k = 0; first_beat_s + k * period < seconds - 0.1; ++k) {
    const double t = first_beat_s + k * period;
    beats.push_back(t);
    const auto start = static_cast<std::size_t>(std::lround(t * sample_rate));
    const float gain = k % 4 == 0 ? 0.8f : 0.5f;
    for (std::size_t i = 0; i < static_cast<std::size_t>(0.06 * sample_rate) && start + i < x.size(); ++i) {
      const double tt = static_cast<double>(i) / sample_rate;
      const double env = std::exp(-tt / 0.012);
      const double kick = std::sin(2.0 * M_PI * (60.0 + 100.0 * std::exp(-tt / 0.01)) * tt);
      x[start + i] += static_cast<float>(gain * env * (0.5 * std::sin(2.0 * M_PI * 1000.0 * tt) + 0.3 * noise(rng) +
                                                       0.6 * kick));
    }
  }
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!f) return {};
  sf_writef_float(f, x.data(), static_cast<sf_count_t>(x.size()));
  sf_close(f);
  return beats;
}

// Runs a shell command; true on exit status 0.
inline bool shell(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; }

}  // namespace t2s::test_songs
