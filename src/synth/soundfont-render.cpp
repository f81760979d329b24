#include "think2sing/synth/soundfont-render.h"

#include <sndfile.h>

#include <cmath>
#include <cstdlib>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/synth/shell-command.h"

namespace t2s {

std::filesystem::path find_soundfont() {
  if (const char* env = std::getenv("THINK2SING_SOUNDFONT"); env && *env) {
    if (!std::filesystem::exists(env)) throw UserError(std::string("THINK2SING_SOUNDFONT: no such file '") + env + "'");
    return env;
  }
  for (const char* p : {"/usr/share/sounds/sf2/TimGM6mb.sf2", "/usr/share/sounds/sf2/FluidR3_GM.sf2",
                        "/usr/share/sounds/sf2/default-GM.sf2"}) {
    if (std::filesystem::exists(p)) return p;
  }
  throw UserError("no General MIDI SoundFont for the band (install the Debian package timgm6mb-soundfont, "
                  "or set THINK2SING_SOUNDFONT; scripts/setup.sh installs it)");
}

StereoAudio render_soundfont(const std::string& midi, int sample_rate, double seconds, const std::filesystem::path& scratch,
                             const std::filesystem::path& soundfont) {
  const std::filesystem::path sf2 = soundfont.empty() ? find_soundfont() : soundfont;
  if (!std::filesystem::exists(sf2)) throw UserError("no such SoundFont '" + sf2.string() + "'");
  const std::filesystem::path mid = scratch / "band.mid", wav = scratch / "band.wav";
  write_file_atomic(mid, midi);
  const std::string command = "fluidsynth -ni -q -R 1 -C 1 -g 0.5 -r " + std::to_string(sample_rate) + " -T wav -O s16 -F " +
                              shell_quote(wav.string()) + " " + shell_quote(sf2.string()) + " " + shell_quote(mid.string());
  std::string output;
  const int status = run_shell(command, &output);
  std::filesystem::remove(mid);
  if (status != 0 || !std::filesystem::exists(wav)) {
    throw UserError("fluidsynth failed (is the Debian package 'fluidsynth' installed? run scripts/setup.sh): " +
                    output.substr(0, 300));
  }
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  if (!f) throw InternalError("cannot read fluidsynth's output: " + std::string(sf_strerror(nullptr)));
  std::vector<float> frames(static_cast<std::size_t>(info.frames) * static_cast<std::size_t>(info.channels));
  sf_readf_float(f, frames.data(), info.frames);
  sf_close(f);
  std::filesystem::remove(wav);
  if (info.samplerate != sample_rate || info.channels < 1) {
    throw InternalError("fluidsynth rendered " + std::to_string(info.channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
  }
  StereoAudio out;
  out.sample_rate = sample_rate;
  const auto len = static_cast<std::size_t>(std::ceil(seconds * sample_rate));
  out.left.assign(len, 0.0f);
  out.right.assign(len, 0.0f);
  const auto ch = static_cast<std::size_t>(info.channels);
  for (std::size_t i = 0; i < len && i < static_cast<std::size_t>(info.frames); ++i) {
    out.left[i] = frames[i * ch];
    out.right[i] = frames[i * ch + (ch > 1 ? 1 : 0)];
  }
  return out;
}

}  // namespace t2s
