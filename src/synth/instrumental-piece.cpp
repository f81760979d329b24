#include "think2sing/synth/instrumental-piece.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "think2sing/synth/midi-file.h"

namespace t2s {
namespace {

constexpr int kTicksPerBeat = 480;
constexpr int kDrumChannel = 9;

int any_of(const std::vector<int>& v, std::mt19937_64& rng) {
  return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
}

// General MIDI programs (0-based) by role.
const std::vector<int> kChordPrograms = {0, 1, 2, 4, 5, 6, 16, 17, 19, 24, 25, 26, 27, 29, 46, 48, 49, 50, 51, 88, 89, 90, 91, 94};
const std::vector<int> kBassPrograms = {32, 33, 34, 35, 36, 37, 38, 39, 43};
const std::vector<int> kLeadPrograms = {40, 41, 42, 56, 57, 58, 59, 60, 61, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73,
                                        74, 75, 79, 80, 81, 84, 11, 12, 8, 21, 22, 24, 25, 26, 27, 29, 30, 105, 110};

}  // namespace

std::string random_instrumental_midi(double seconds, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double bpm = 70.0 + 90.0 * u(rng);
  const int beats_per_bar = u(rng) < 0.2 ? 3 : 4;
  const int bars = std::max(1, static_cast<int>(std::ceil(seconds * bpm / 60.0 / beats_per_bar)));
  const int tonic = 48 + std::uniform_int_distribution<int>(0, 11)(rng);
  static constexpr std::array<int, 7> kMajor = {0, 2, 4, 5, 7, 9, 11}, kMinor = {0, 2, 3, 5, 7, 8, 10};
  const auto& scale = u(rng) < 0.5 ? kMajor : kMinor;
  const auto degree = [&](int d) { return tonic + 12 * (d >= 0 ? d / 7 : -((-d + 6) / 7)) + scale[((d % 7) + 7) % 7]; };
  const auto bar_tick = [&](int bar) { return static_cast<std::uint32_t>(bar * beats_per_bar * kTicksPerBeat); };
  std::vector<int> roots(static_cast<std::size_t>(bars));
  for (auto& r : roots) r = any_of({0, 3, 4, 5, 1, 2}, rng);

  std::vector<MidiTrack> tracks;
  if (u(rng) < 0.85) {  // chords: held, or struck on the beats
    MidiTrack t{"chords", {}};
    t.program(0, 0, any_of(kChordPrograms, rng));
    const bool held = u(rng) < 0.5;
    const int velocity = 50 + static_cast<int>(40 * u(rng));
    for (int b = 0; b < bars; ++b)
      for (int beat = 0; beat < (held ? 1 : beats_per_bar); ++beat) {
        const std::uint32_t at = bar_tick(b) + static_cast<std::uint32_t>(beat * kTicksPerBeat);
        const std::uint32_t len = held ? static_cast<std::uint32_t>(beats_per_bar * kTicksPerBeat - 20) : kTicksPerBeat * 3 / 4;
        for (int k : {0, 2, 4}) t.note(at, len, 0, degree(roots[static_cast<std::size_t>(b)] + k), velocity);
      }
    tracks.push_back(std::move(t));
  }
  if (u(rng) < 0.8) {  // bass: the root on the beats
    MidiTrack t{"bass", {}};
    t.program(0, 1, any_of(kBassPrograms, rng));
    for (int b = 0; b < bars; ++b)
      for (int beat = 0; beat < beats_per_bar; beat += u(rng) < 0.5 ? 1 : 2)
        t.note(bar_tick(b) + static_cast<std::uint32_t>(beat * kTicksPerBeat), kTicksPerBeat * 9 / 10, 1,
               degree(roots[static_cast<std::size_t>(b)]) - 24, 90);
    tracks.push_back(std::move(t));
  }
  if (u(rng) < 0.6) {  // drums: kick, snare, hats
    MidiTrack t{"drums", {}};
    for (int b = 0; b < bars; ++b)
      for (int eighth = 0; eighth < 2 * beats_per_bar; ++eighth) {
        const std::uint32_t at = bar_tick(b) + static_cast<std::uint32_t>(eighth * kTicksPerBeat / 2);
        t.note(at, kTicksPerBeat / 4, kDrumChannel, 42, 60 + static_cast<int>(30 * u(rng)));
        if (eighth % 4 == 0) t.note(at, kTicksPerBeat / 4, kDrumChannel, 36, 100);
        if (eighth % 4 == 2) t.note(at, kTicksPerBeat / 4, kDrumChannel, 38, 95);
      }
    tracks.push_back(std::move(t));
  }
  if (tracks.empty() || u(rng) < 0.9) {  // the lead: a melody in the voice's range, with rests and vibrato
    MidiTrack t{"lead", {}};
    t.program(0, 2, any_of(kLeadPrograms, rng));
    t.control(0, 2, 1, static_cast<int>(60 * u(rng)));  // modulation (vibrato)
    int d = 7 + std::uniform_int_distribution<int>(-3, 5)(rng);
    std::uint32_t at = 0;
    const std::uint32_t end = bar_tick(bars);
    while (at < end) {
      const std::uint32_t len = static_cast<std::uint32_t>(kTicksPerBeat * any_of({1, 1, 2, 2, 2, 4, 4, 8}, rng) / 2);
      if (u(rng) < 0.8) t.note(at, len - 10, 2, std::clamp(degree(d), 55, 88), 70 + static_cast<int>(40 * u(rng)));
      d += std::uniform_int_distribution<int>(-2, 2)(rng);
      d = std::clamp(d, 2, 16);
      at += len;
    }
    tracks.push_back(std::move(t));
  }
  return midi_file_bytes(tracks, kTicksPerBeat, bpm, beats_per_bar);
}

}  // namespace t2s
