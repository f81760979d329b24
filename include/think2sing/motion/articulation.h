#pragma once
// The mouth sings the words: an articulation layer over Intensity2Motion (JALI-style jaw and lip
// actions per viseme), run after the jaw stage when the lyrics' phonemes are known
// (lyrics/phoneme-timing.h).
//
// Each timed phone asks for a jaw opening (ARKit JawOpen units, 1 = kLiveLinkJawOpenRadians) and
// lip actions (mouthClose as a share of the opening: the seal of /m b p/; mouthFunnel and
// mouthPucker for rounded vowels and /ʃ r w/; mouthStretch for spread ones; mouthRollLower for
// /f v/; mouthPress after a closure). Neighbouring phones blend by dominance (Cohen & Massaro):
// a phone's pull decays exponentially with its distance in time, the closed mouth pulls in the
// gaps between phones (so the jaw closes within ~0.1 s of a line's last note), bilabials and
// labiodentals pull the lips harder than vowels do, and a bilabial's frame nearest its middle is sealed whatever
// its neighbours ask. A vowel's opening grows with the voice's loudness and pitch in its line
// (singers open wider on loud and high notes; docs/MODEL.md has the figures used).
//
// The layer owns the jaw opening and those lip channels where phones are near; elsewhere inside a
// line (a word the G2P could not read) the audio-driven jaw stays. Outside the known lines the
// mouth rests (jaw and lip channels fade to closed). Smile, frown, dimple and every upper-face
// channel are left as the generator made them, so the subtitles keep the mouth's expression.
#include <utility>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/lyrics/phoneme-timing.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct ArticulationConfig {
  double decay_s = 0.035;          // a phone's dominance falls by e over this distance (0.045 / 0.035 / 0.028 on
                                   // nitsong004 word-timed: dips per boundary 0.66 / 0.70 / 0.77, p95 per-frame JawOpen
                                   // step 0.10 / 0.125 / 0.14; the middle one kept)
  double lip_dominance = 3.0;      // bilabials' and labiodentals' pull on the lips (vowels 1)
  double consonant_dominance = 2.0;  // a consonant's pull on the jaw (vowels 1): the jaw rises between syllables
  double rest_dominance = 0.02;    // below this total pull the layer lets go (silence, unknown words)
  double silence_dominance = 2.0;  // the closed mouth's pull between phones (x 1 - exp(-distance / decay_s))
  double rest_fade_s = 0.15;       // outside the lines the mouth closes over this
  double loud_gain = 0.45;         // a vowel's opening: x (1 - loud_gain + loud_gain * loudness share) ...
  double pitch_gain = 0.25;        // ... x (1 + pitch_gain * octaves above the line's median), clamped
  double max_amplitude = 1.2;
};

struct ArticulationInput {
  std::vector<TimedPhone> phones;                   // sorted by start
  std::vector<std::pair<double, double>> lines;     // sung lines [start, end], seconds; the mouth rests outside
};

// Per motion frame, what the layer asks (exposed for tests and the docs' figures):
struct ArticulationTrack {
  std::vector<float> jaw_open;   // JawOpen units
  std::vector<float> seal;       // share of the opening the lips close (mouthClose = seal x jaw_open)
  std::vector<float> funnel, pucker, stretch, roll_lower, press;
  std::vector<float> coverage;   // in [0, 1]: how much the layer owns the frame
  std::vector<float> in_line;    // 1 inside a line, fading to 0 outside over rest_fade_s
};

// `voice`: the voice's features on the motion's frames (a stem, the vocal estimate or the mix).
// `gate`, when not empty (one value per frame in [0, 1]: the jaw stage's JawVoicing::loud), scales
// the opening the layer asks for, so that the mouth stays shut where the jaw stage hears no voice
// (a pause, an instrumental stretch a misaligned line covers).
ArticulationTrack articulation_track(const ArticulationInput& input, const FrameFeatures& voice, std::size_t frames,
                                     double fps, const ArticulationConfig& config = {},
                                     const std::vector<float>& gate = {});

// Writes the track into the motion: jaw x rotation and the lip channels found by name (ARKit
// spelling: mouthClose, mouthFunnel, mouthPucker, mouthStretchLeft/Right, mouthRollLower,
// mouthPressLeft/Right). UserError when the track's length differs from the motion's.
void apply_articulation(MotionSequence& motion, const ArticulationTrack& track);

}  // namespace t2s
