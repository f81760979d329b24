#pragma once
// The corpus' band: a score arranged for drums, bass, chords and a lead instrument in one of
// several styles (pop, rock, ballad, funk, reggae, waltz; syncopated ones included, so that beat
// tracking meets off-beat accents), written as MIDI with General MIDI programs, and rendered by
// fluidsynth from a SoundFont (synth/soundfont-render.h). The lead plays where the voice rests for
// a bar or more (intro, bridge, outro), as a real band's does. Then the mix: the voice in a room
// (a small reverb), centred, over the stereo band at a chosen level.
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "think2sing/synth/midi-file.h"
#include "think2sing/synth/score.h"
#include "think2sing/synth/soundfont-render.h"

namespace t2s {

struct Arrangement {
  std::string style;  // "pop", "rock", "ballad", "funk", "reggae", "waltz"
  int chord_program = 0, bass_program = 32, lead_program = 73;  // General MIDI programs (0-based)
  std::vector<MidiTrack> tracks;                                // drums, bass, chords, lead
  std::string midi;                                             // the MIDI file's bytes
};

// Arranges `score` (its key, meter, tempo and where the voice sings) for a band; the style is drawn
// from rng, weighted by the score's meter and emotions. Every beat of timing.beat_times is a beat
// of the band.
Arrangement arrange_band(const Score& score, const ScoreTiming& timing, std::mt19937_64& rng);

// `x` (mono) in the voice's room, in place: (1 - wet) x + wet x a Schroeder reverb of x (four
// combs, two all-passes). The mix's voice is the vocal in the room with reverb_wet.
void in_room(std::vector<float>& x, int sample_rate, double wet);

struct Mix {
  std::vector<float> interleaved;  // stereo, peak 0.9
  double voice_over_band_db = 0.0;
};

// The dry vocal with a reverb send of `reverb_wet` (0..1), centred, over the band scaled so that the
// vocal's active RMS is `voice_over_band_db` above the band's (negative: below).
Mix mix_tracks(const std::vector<float>& vocal, const StereoAudio& band, double voice_over_band_db, double reverb_wet);

}  // namespace t2s
