#pragma once
// Fundamental frequency of one analysis window with aubio's `yinfft` (YIN on a
// spectrally weighted difference function), and a voicing value: the window's normalised
// autocorrelation at that period (aubio 0.4.9's own yinfft confidence is 0 for mid-range
// notes, aubio issue #167).
//
// Not thread-safe per object.
#include <cstddef>
#include <memory>

namespace t2s {

struct PitchEstimate {
  double f0_hz = 0.0;       // 0 when unvoiced
  double confidence = 0.0;  // periodicity in [0, 1]: normalised autocorrelation at the period
  bool voiced() const { return f0_hz > 0.0; }
};

struct PitchConfig {
  int sample_rate = 16000;     // Hz
  int window = 1024;           // samples: 64 ms, two periods of 31 Hz
  double min_hz = 60.0;        // below: unvoiced (singing range B1..)
  double max_hz = 1600.0;      // above: unvoiced
  double min_confidence = 0.6; // periodicity needed to call a window voiced
  double tolerance = 0.85;     // yinfft threshold on the normalised difference function
  double silence_dbfs = -60.0; // windows quieter than this are unvoiced
};

class PitchTracker {
 public:
  explicit PitchTracker(const PitchConfig& config = {});
  ~PitchTracker();
  PitchTracker(const PitchTracker&) = delete;
  PitchTracker& operator=(const PitchTracker&) = delete;

  const PitchConfig& config() const { return config_; }

  // window: config().window samples centred on the frame time.
  PitchEstimate estimate(const float* window);

 private:
  PitchConfig config_;
  struct Aubio;  // aubio objects, kept out of this header
  std::unique_ptr<Aubio> aubio_;
};

// MIDI note number of a frequency (A4 = 440 Hz = 69); fractional. f must be > 0.
double hz_to_midi(double hz);
double midi_to_hz(double midi);

// Parses a note name like "C4", "F#3", "Bb2" (octave 4 contains A4 = 440 Hz) into a MIDI number;
// returns false when malformed.
bool parse_note_name(const char* name, int* midi);

}  // namespace t2s
