#pragma once
// The jaw follows the voice: after Intensity2Motion, the jaw closes in the quiet frames of a song
// (pauses, breaths, the silence around it) and stays open through a sung note.
//
// Why a stage of its own: on real recordings the generator's jaw keeps its syllable rhythm into
// the pauses and sinks towards closed on long, high notes that the Festival-sung corpus never has
// (docs/MODEL.md, "The jaw follows the voice", measures both on tests/data/real/). The stage uses
// only the audio features, never the subtitles, so an edit still changes the motion only from the
// edited window on. It leaves loud stretches alone: telling a voice from a band there is the
// front end's job (`--separate-vocals`, `--vocals`), and closing the jaw on a loud frame the pitch
// tracker missed would cut into singing.
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct JawVoicingConfig {
  double below_peak_db = 25.0;  // a frame is loud within this of the song's 95th-percentile loudness
  double attack_s = 0.03;       // envelopes rise this fast (one-pole time constant, seconds) ...
  double release_s = 0.12;      // ... and fall this slowly; run forwards and backwards, so the jaw
                                // also opens this much before a note
  double gain = 1.3;            // a smoothed envelope >= 1 / gain counts as fully on
  double open_fraction = 0.75;  // a sung frame opens the jaw at least this fraction of the training
                                // corpus's mean opening (0.5, then 0.6 until the ninth retrain; chosen
                                // on the development set, docs/MODEL.md "The jaw follows the voice")
};

// Two envelopes per motion frame, each [T] in [0, 1], smoothed forwards and backwards:
struct JawVoicing {
  std::vector<float> loud;  // the frame is loud (someone may sing): the jaw may open
  std::vector<float> sung;  // loud and pitched, weighted by pitch confidence: a note is sung
};

// Depends on the whole song only through its loudness percentile.
JawVoicing jaw_voicing(const FrameFeatures& features, const JawVoicingConfig& config = {});

// jaw opening (axis-angle x, radians, positive = open) <- loud * max(opening, sung * open_fraction *
// mean_opening); the other two jaw axes are scaled by `loud`. The envelopes have one value per
// motion frame (UserError otherwise); a negative mean_opening counts as 0.
void apply_jaw_voicing(MotionSequence& motion, const JawVoicing& voicing, double mean_opening,
                       const JawVoicingConfig& config = {});

}  // namespace t2s
