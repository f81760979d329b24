#pragma once
// fluidsynth (Debian `fluidsynth`) with a General MIDI SoundFont (Debian `timgm6mb-soundfont` or
// `fluid-soundfont-gm`) as the corpus' band: a MIDI file in, stereo audio out, with fluidsynth's
// reverb and chorus on.
#include <filesystem>
#include <string>
#include <vector>

namespace t2s {

// $THINK2SING_SOUNDFONT when set, else the first of Debian's General MIDI SoundFonts that exists.
// Throws UserError naming the packages when there is none.
std::filesystem::path find_soundfont();

struct StereoAudio {
  int sample_rate = 16000;
  std::vector<float> left, right;
};

// Renders `midi` (the bytes of a MIDI file) through fluidsynth at `sample_rate`, cut or padded to
// `seconds`. `scratch` is a directory for the two temporary files; `soundfont` is find_soundfont()'s
// when empty. Throws UserError when fluidsynth is missing or fails.
StereoAudio render_soundfont(const std::string& midi, int sample_rate, double seconds, const std::filesystem::path& scratch,
                             const std::filesystem::path& soundfont = {});

}  // namespace t2s
