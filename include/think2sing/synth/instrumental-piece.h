#pragma once
// Random instrumental pieces as MIDI, for the singing-voice detector's bands: a tempo and a key, a
// chord instrument, a bass line, drums, and a lead melody in the voice's range on an instrument
// that a voice detector could mistake for a voice (strings, brass, reeds, pipes, guitars, synth
// leads, vibraphone, harmonica; never the General MIDI choir or voice programs), each part
// present or not by chance. Rendered through a SoundFont (synth/soundfont-render.h) they are bands
// with no voice at all.
#include <random>
#include <string>

namespace t2s {

// The bytes of a MIDI file of about `seconds`; deterministic for a given rng state.
std::string random_instrumental_midi(double seconds, std::mt19937_64& rng);

}  // namespace t2s
