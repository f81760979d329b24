#include "think2sing/audio/pitch-tracker.h"

#include <mutex>

#include "think2sing/audio/fftw-planner.h"

#include <aubio/aubio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "think2sing/audio/loudness.h"
#include "think2sing/core/error.h"

namespace t2s {

struct PitchTracker::Aubio {
  aubio_pitch_t* pitch = nullptr;
  fvec_t* in = nullptr;
  fvec_t* out = nullptr;
  ~Aubio() {
    if (pitch) {
      std::lock_guard lock(fftw_planner_mutex());  // aubio destroys an FFTW plan
      del_aubio_pitch(pitch);
    }
    if (in) del_fvec(in);
    if (out) del_fvec(out);
  }
};

PitchTracker::PitchTracker(const PitchConfig& config) : config_(config), aubio_(std::make_unique<Aubio>()) {
  const auto win = static_cast<uint_t>(config_.window);
  // hop == window: aubio copies each given window whole, so the caller controls centring.
  {
    std::lock_guard lock(fftw_planner_mutex());  // aubio makes an FFTW plan
    aubio_->pitch = new_aubio_pitch("yinfft", win, win, static_cast<uint_t>(config_.sample_rate));
  }
  if (!aubio_->pitch) throw InternalError("aubio: cannot create the yinfft pitch detector");
  aubio_pitch_set_unit(aubio_->pitch, "Hz");
  aubio_pitch_set_tolerance(aubio_->pitch, static_cast<smpl_t>(config_.tolerance));
  aubio_pitch_set_silence(aubio_->pitch, -120.0f);  // silence is judged below, on our RMS
  aubio_->in = new_fvec(win);
  aubio_->out = new_fvec(1);
}

PitchTracker::~PitchTracker() = default;

namespace {

// Normalised autocorrelation of `x` at lag `lag` (1 for a perfectly periodic window).
double periodicity(const float* x, int n, int lag) {
  if (lag <= 0 || lag >= n) return 0.0;
  double xy = 0.0, xx = 0.0, yy = 0.0;
  for (int i = 0; i + lag < n; ++i) {
    xy += static_cast<double>(x[i]) * x[i + lag];
    xx += static_cast<double>(x[i]) * x[i];
    yy += static_cast<double>(x[i + lag]) * x[i + lag];
  }
  return xx > 0.0 && yy > 0.0 ? xy / std::sqrt(xx * yy) : 0.0;
}

}  // namespace

PitchEstimate PitchTracker::estimate(const float* window) {
  for (int i = 0; i < config_.window; ++i) aubio_->in->data[i] = window[i];
  aubio_pitch_do(aubio_->pitch, aubio_->in, aubio_->out);
  PitchEstimate e;
  const double f0 = aubio_->out->data[0];
  // Silence is judged on the centre 25 ms, the span the frame stands for.
  const int centre = config_.sample_rate / 40;
  const double level = rms_dbfs(window + (config_.window - centre) / 2, static_cast<std::size_t>(centre));
  if (level < config_.silence_dbfs || !(f0 >= config_.min_hz && f0 <= config_.max_hz)) return e;
  // aubio 0.4.9's yinfft confidence is 0 for mid-range notes (aubio issue #167), so the
  // confidence is the window's normalised autocorrelation at the yinfft period instead.
  const double period = config_.sample_rate / f0;
  const int lag = static_cast<int>(std::floor(period));
  const double best = std::max(periodicity(window, config_.window, lag), periodicity(window, config_.window, lag + 1));
  e.confidence = std::clamp(best, 0.0, 1.0);
  if (e.confidence >= config_.min_confidence) e.f0_hz = f0;
  return e;
}

double hz_to_midi(double hz) { return 69.0 + 12.0 * std::log2(hz / 440.0); }
double midi_to_hz(double midi) { return 440.0 * std::exp2((midi - 69.0) / 12.0); }

bool parse_note_name(const char* name, int* midi) {
  static const int kOffsets[7] = {9, 11, 0, 2, 4, 5, 7};  // A B C D E F G
  if (!name || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  const int letter = std::toupper(static_cast<unsigned char>(name[0])) - 'A';
  if (letter < 0 || letter > 6) return false;
  int semitone = kOffsets[letter];
  const char* p = name + 1;
  while (*p == '#' || *p == 'b' || *p == 's') semitone += (*p++ == 'b') ? -1 : 1;
  char* end = nullptr;
  const long octave = std::strtol(p, &end, 10);
  if (end == p || *end != '\0' || octave < -1 || octave > 9) return false;
  *midi = static_cast<int>((octave + 1) * 12 + semitone);
  return true;
}

}  // namespace t2s
