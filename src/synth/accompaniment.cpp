#include "think2sing/synth/accompaniment.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

constexpr int kTicksPerBeat = 480;
constexpr int kStepsPerBeat = 4;  // patterns are written in sixteenths
constexpr int kDrums = 9, kBass = 0, kChords = 1, kLead = 2;  // MIDI channels
// General MIDI percussion keys.
constexpr int kKick = 36, kSnare = 38, kSideStick = 37, kClosedHat = 42, kOpenHat = 46, kRide = 51, kCrash = 49;

// One bar of a style, a character per sixteenth: 'x' hit, 'o' accented, '.' nothing. The bass and
// chord patterns say where a note starts; it lasts until the next start or the bar's end.
struct Style {
  const char* name;
  int beats_per_bar;
  const char* kick;
  const char* snare;
  const char* hat;
  int hat_key;
  int snare_key;
  const char* bass;
  const char* chords;
  std::array<int, 4> chord_programs;
  std::array<int, 3> bass_programs;
  std::array<int, 3> lead_programs;
};

const Style kStyles[] = {
    {"pop", 4, "o.......x.x.....", "....o.......o...", "x.x.x.x.x.x.x.x.", kClosedHat, kSnare,
     "o.....x.x.......", "o.......x.......", {0, 4, 25, 24}, {33, 34, 32}, {65, 73, 80}},
    {"rock", 4, "o.....x.o.......", "....o.......o...", "x.x.x.x.x.x.x.x.", kRide, kSnare,
     "o.x.x.x.o.x.x.x.", "o...x...o...x...", {29, 30, 16, 27}, {34, 33, 34}, {29, 30, 56}},
    {"ballad", 4, "o.........x.....", "........x.......", "x...x...x...x...", kClosedHat, kSideStick,
     "o.......x.......", "o...............", {48, 0, 89, 46}, {32, 35, 32}, {73, 40, 71}},
    {"funk", 4, "o.....x...x..x..", "....o..x.x..o...", "xxxxxxxxxxxxxxxx", kClosedHat, kSnare,
     "o..x..x...x.x..x", "..x...x...x...x.", {7, 4, 27, 28}, {36, 37, 38}, {61, 65, 66}},
    {"reggae", 4, "........o.......", "........o.......", "..x...x...x...x.", kClosedHat, kSideStick,
     "o...x.x.....x...", "..x...x...x...x.", {0, 16, 27, 4}, {33, 32, 38}, {56, 65, 19}},
    {"waltz", 3, "o...........", "....x...x...", "x.x.x.x.x.x.", kClosedHat, kSideStick,
     "o...........", "....x...x...", {21, 0, 48, 24}, {32, 33, 58}, {40, 73, 71}},
    {"ballad", 3, "o...........", "........x...", "x...x...x...", kClosedHat, kSideStick,
     "o.......x...", "o...........", {48, 0, 46, 89}, {32, 35, 42}, {73, 68, 40}},
};

// The style: the meter decides the family; angry songs lean to rock, sad and tender ones to ballads.
const Style& choose_style(const Score& score, std::mt19937_64& rng) {
  int calm = 0, loud = 0;
  for (const auto& l : score.lines) {
    calm += l.emotion == Emotion::kSad || l.emotion == Emotion::kTender;
    loud += l.emotion == Emotion::kAngry;
  }
  std::vector<double> weight;
  for (const auto& st : kStyles) {
    double w = st.beats_per_bar == score.beats_per_bar ? 1.0 : 0.0;
    const std::string name = st.name;
    if (name == "ballad") w *= 1.0 + 2.0 * calm / std::max<std::size_t>(1, score.lines.size());
    if (name == "rock") w *= 1.0 + 3.0 * loud / std::max<std::size_t>(1, score.lines.size());
    weight.push_back(w);
  }
  std::discrete_distribution<std::size_t> pick(weight.begin(), weight.end());
  return kStyles[pick(rng)];
}

// Beats (from 0) where the voice sings a note, as [start, end) spans.
std::vector<std::pair<double, double>> sung_beats(const Score& s, const ScoreTiming& timing) {
  std::vector<std::pair<double, double>> spans;
  const double beat = s.beat_seconds();
  for (const auto& n : timing.notes) {
    const double a = n.start / beat, b = n.end / beat;
    if (!spans.empty() && a - spans.back().second < 0.75) spans.back().second = std::max(spans.back().second, b);
    else spans.emplace_back(a, b);
  }
  return spans;
}

bool voice_rests(const std::vector<std::pair<double, double>>& spans, double a, double b) {
  for (const auto& [s, e] : spans)
    if (s < b && e > a) return false;
  return true;
}

std::uint32_t ticks(double beats) { return static_cast<std::uint32_t>(std::lround(beats * kTicksPerBeat)); }


double active_rms(const std::vector<float>& x) {
  double sum = 0.0;
  std::size_t n = 0;
  for (float v : x)
    if (std::abs(v) > 1e-4f) sum += static_cast<double>(v) * v, ++n;
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// Schroeder reverb (four combs, two all-passes) of a mono signal, all wet: the voice's room.
std::vector<float> room(const std::vector<float>& x, int sample_rate) {
  std::vector<float> wet(x.size(), 0.0f);
  const double scale = sample_rate / 16000.0;
  for (int delay_ms10 : {297, 371, 411, 437}) {
    const auto d = static_cast<std::size_t>(delay_ms10 * 1.6 * scale);
    std::vector<float> buf(d, 0.0f);
    std::size_t k = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const float y = buf[k];
      buf[k] = x[i] + 0.8f * y;
      k = (k + 1) % d;
      wet[i] += 0.25f * y;
    }
  }
  for (int delay : {556, 185}) {
    const auto d = static_cast<std::size_t>(delay * scale);
    std::vector<float> buf(d, 0.0f);
    std::size_t k = 0;
    for (auto& v : wet) {
      const float b = buf[k];
      const float y = -0.7f * v + b;
      buf[k] = v + 0.7f * y;
      k = (k + 1) % d;
      v = y;
    }
  }
  return wet;
}

}  // namespace

Arrangement arrange_band(const Score& s, const ScoreTiming& timing, std::mt19937_64& rng) {
  const Style& st = choose_style(s, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> vel_jitter(-8, 8);
  Arrangement a;
  a.style = st.name;
  a.chord_program = st.chord_programs[static_cast<std::size_t>(u(rng) * 4) % 4];
  a.bass_program = st.bass_programs[static_cast<std::size_t>(u(rng) * 3) % 3];
  a.lead_program = st.lead_programs[static_cast<std::size_t>(u(rng) * 3) % 3];

  MidiTrack drums{"drums", {}}, bass{"bass", {}}, chords{"chords", {}}, lead{"lead", {}};
  const int pans[3] = {64, 40 + static_cast<int>(u(rng) * 20), 70 + static_cast<int>(u(rng) * 25)};
  MidiTrack* pitched[3] = {&bass, &chords, &lead};
  const int programs[3] = {a.bass_program, a.chord_program, a.lead_program};
  for (int c = 0; c < 3; ++c) {
    pitched[c]->program(0, c, programs[c]);
    pitched[c]->control(0, c, 10, pans[c]);                                    // pan
    pitched[c]->control(0, c, 91, 30 + static_cast<int>(u(rng) * 60));       // reverb send
    pitched[c]->control(0, c, 7, c == kChords ? 85 : 100);                    // volume
  }
  drums.control(0, kDrums, 91, 20 + static_cast<int>(u(rng) * 40));

  // One chord per bar from a diatonic progression.
  static const int major[][4] = {{0, 4, 5, 3}, {0, 3, 4, 0}, {0, 5, 3, 4}, {0, 3, 0, 4}};
  static const int minor[][4] = {{0, 5, 2, 6}, {0, 3, 4, 0}, {0, 6, 5, 4}, {0, 3, 6, 4}};
  const int* prog = s.minor ? minor[static_cast<std::size_t>(u(rng) * 4) % 4] : major[static_cast<std::size_t>(u(rng) * 4) % 4];
  const int bpb = st.beats_per_bar, steps = bpb * kStepsPerBeat;
  const double total_beats = timing.duration / s.beat_seconds();
  const int bars = static_cast<int>(std::ceil(total_beats / bpb - 1e-9));
  const auto spans = sung_beats(s, timing);
  const double first_sung = spans.empty() ? total_beats : spans.front().first;
  auto hits = [&](MidiTrack& t, int channel, const char* pattern, int key, int bar, int velocity) {
    for (int k = 0; k < steps; ++k) {
      if (pattern[k] == '.') continue;
      const double at = bar * bpb + static_cast<double>(k) / kStepsPerBeat;
      if (at >= total_beats - 1e-6) break;
      t.note(ticks(at), ticks(0.2), channel, key, (pattern[k] == 'o' ? velocity + 15 : velocity) + vel_jitter(rng));
    }
  };
  // Notes of a pattern, each held until the next start (or the bar's end).
  auto held = [&](MidiTrack& t, int channel, const char* pattern, const std::vector<int>& keys, int bar, int velocity, double legato) {
    for (int k = 0; k < steps; ++k) {
      if (pattern[k] == '.') continue;
      int next = k + 1;
      while (next < steps && pattern[next] == '.') ++next;
      const double at = bar * bpb + static_cast<double>(k) / kStepsPerBeat;
      if (at >= total_beats - 1e-6) break;
      const double len = std::min(static_cast<double>(next - k) / kStepsPerBeat * legato, total_beats - at);
      for (int key : keys) t.note(ticks(at), ticks(len), channel, key, (pattern[k] == 'o' ? velocity + 10 : velocity) + vel_jitter(rng));
    }
  };
  int bass_tonic = s.tonic_midi - 24;
  while (bass_tonic < 33) bass_tonic += 12;  // E1..: where General MIDI basses sound
  int lead_degree = 7 + static_cast<int>(u(rng) * 3);
  for (int bar = 0; bar < bars; ++bar) {
    const double bar_start = bar * bpb;
    // Drums: the intro's first bar is hats alone (a count-in); a crash where the voice comes in.
    const bool count_in = bar == 0 && first_sung >= bpb;
    if (!count_in) {
      hits(drums, kDrums, st.kick, kKick, bar, 90);
      hits(drums, kDrums, st.snare, st.snare_key, bar, 80);
    }
    hits(drums, kDrums, st.hat, st.hat_key, bar, 55);
    if (bar > 0 && std::abs(bar_start - std::floor(first_sung / bpb) * bpb) < 1e-9) drums.note(ticks(bar_start), ticks(1), kDrums, kCrash, 90);
    if (bar % 4 == 3 && u(rng) < 0.5 && bar_start + bpb - 0.5 < total_beats - 1e-6) drums.note(ticks(bar_start + bpb - 0.5), ticks(0.25), kDrums, kOpenHat, 70);

    const int root = prog[bar % 4];
    held(bass, kBass, st.bass, {scale_degree_midi(s, bass_tonic, root)}, bar, 90, 0.9);
    std::vector<int> chord;
    for (int k : {0, 2, 4}) chord.push_back(scale_degree_midi(s, s.tonic_midi, root + k));
    held(chords, kChords, st.chords, chord, bar, 60, 0.95);

    // Lead: a melody of chord tones and steps wherever the voice rests for the whole bar.
    if (voice_rests(spans, bar_start, bar_start + bpb)) {
      double at = bar_start;
      while (at < bar_start + bpb - 1e-9 && at < total_beats - 1e-6) {
        const double len = std::min({u(rng) < 0.5 ? 1.0 : 0.5 + (u(rng) < 0.3 ? 1.5 : 0.0), bar_start + bpb - at, total_beats - at});
        const double r = u(rng);
        lead_degree += r < 0.3 ? 1 : r < 0.6 ? -1 : r < 0.75 ? 2 : r < 0.9 ? -2 : 0;
        lead_degree = std::clamp(lead_degree, 5, 13);
        lead.note(ticks(at), ticks(len * 0.92), kLead, scale_degree_midi(s, s.tonic_midi, lead_degree), 80 + vel_jitter(rng));
        at += len;
      }
    }
  }
  a.tracks = {drums, bass, chords, lead};
  a.midi = midi_file_bytes(a.tracks, kTicksPerBeat, s.bpm, bpb);
  return a;
}


void in_room(std::vector<float>& x, int sample_rate, double wet) {
  const auto reverb = room(x, sample_rate);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>((1.0 - wet) * x[i] + wet * reverb[i]);
}

Mix mix_tracks(const std::vector<float>& vocal, const StereoAudio& band, double voice_over_band_db, double reverb_wet) {
  std::vector<float> voice = vocal;
  if (reverb_wet > 0.0) in_room(voice, band.sample_rate, reverb_wet);
  std::vector<float> mono(band.left.size());
  for (std::size_t i = 0; i < mono.size(); ++i) mono[i] = 0.5f * (band.left[i] + band.right[i]);
  const double rv = active_rms(voice), rb = active_rms(mono);
  const double g = rb > 0 ? rv / rb * std::pow(10.0, -voice_over_band_db / 20.0) : 0.0;
  const std::size_t n = std::max(voice.size(), band.left.size());
  Mix m;
  m.voice_over_band_db = voice_over_band_db;
  m.interleaved.assign(2 * n, 0.0f);
  float peak = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const float v = i < voice.size() ? voice[i] : 0.0f;
    const float l = i < band.left.size() ? band.left[i] : 0.0f, r = i < band.right.size() ? band.right[i] : 0.0f;
    m.interleaved[2 * i] = v + static_cast<float>(g) * l;
    m.interleaved[2 * i + 1] = v + static_cast<float>(g) * r;
    peak = std::max({peak, std::abs(m.interleaved[2 * i]), std::abs(m.interleaved[2 * i + 1])});
  }
  if (peak > 0)
    for (auto& v : m.interleaved) v *= 0.9f / peak;
  return m;
}

}  // namespace t2s
