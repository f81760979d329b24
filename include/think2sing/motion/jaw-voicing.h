#pragma once
// The jaw follows the voice: after Intensity2Motion, the jaw closes in the quiet frames of a song
// (pauses, breaths, the silence around it) and stays open through a sung note.
//
// Why a stage of its own: on real recordings the generator's jaw keeps its syllable rhythm into
// the pauses and sinks towards closed on long, high notes that the Festival-sung corpus never has
// (docs/MODEL.md, "The jaw follows the voice", measures both on tests/data/real/). The stage uses
// only the audio features, never the subtitles, so an edit still changes the motion only from the
// edited window on.
//
// Under a band, loudness and pitch do not tell the voice from the instruments. When the voice's own
// features are given (a stem, or the vocal estimate of the mix) and they show a live voice
// (audio/live-voice.h: its pitch wavers inside notes), the stage also
//   - gates both envelopes by the voice's pitch-moving share: the jaw stays shut where the band
//     plays level notes (an intro, a solo), and
//   - lets the floor follow the voice's syllables (its loudness under the local maximum), with a
//     shorter release: the sung jaw articulates instead of being held at one opening.
// A level-pitched voice (Festival, a hard pitch correction) gets the stage without either
// (live weight 0; in between the two are mixed linearly), so the synthetic corpus's songs are
// treated exactly as before. docs/MODEL.md ("The jaw under a band") has the figures.
//
// Under a band the singing-voice detector's spans (audio/voice-detector.h, Analysis::voice_activity),
// when given, also bound both envelopes: before the first span and after the last one (an
// instrumental intro and outro; all of a song in which the detector hears no voice) the jaw is shut,
// whatever the band's loudness and pitch, opening and closing with the envelopes' attack and release.
// Between spans the stage is as without them: the detector misses real voices there (a miss shut
// slowmotiondream's singing, docs/MODEL.md "The jaw under a band: the detector's spans").
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/live-voice.h"
#include "think2sing/audio/vocal-activity.h"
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
  // A live voice (chosen on the development set, docs/MODEL.md "The jaw under a band"):
  double live_release_s = 0.05;       // the envelopes' and the gate's release
  double live_open_fraction = 1.0;    // the floor at a syllable's peak
  double syllable_depth = 0.5;        // the floor falls by up to this fraction between syllables ...
  double syllable_range_db = 10.0;    // ... reached this far under the voice's local maximum ...
  double syllable_window_s = 0.3;     // ... taken over +- this
  double syllable_release_s = 0.06;   // the floor's modulation closes this fast (opens at attack_s)
  double moving_full = 0.5;           // a pitch-moving share this high opens the gate fully
  double voice_span_pad_s = 0.05;     // the detector's spans widened by this at each edge
  bool voice_spans_edges_only = true;  // shut only before the first span and after the last one
                                       // (false: outside every span; measured, not the default)
  LiveVoiceConfig live;
};

// Per motion frame, each [T], smoothed forwards and backwards:
struct JawVoicing {
  std::vector<float> loud;   // in [0, 1]: the frame is loud (someone may sing): the jaw may open
  std::vector<float> floor;  // the jaw opens at least floor x the corpus's mean opening (at most the larger open_fraction)
  double liveliness = 0.0;   // of the voice's features (audio/live-voice.h); 0 without them
  double live = 0.0;         // live_weight(liveliness): how far the live-voice gate applied
};

// `features` are what the model hears (the mix, a stem, or the vocal estimate); `voice`, when not
// null, the voice's own features on the same frames (UserError when the lengths differ);
// `voice_spans`, when not null, where the detector hears the voice sing (seconds, sorted). Depends
// on the whole song only through loudness percentiles and the voice's liveliness.
JawVoicing jaw_voicing(const FrameFeatures& features, const FrameFeatures* voice = nullptr,
                       const std::vector<Phrase>* voice_spans = nullptr, const JawVoicingConfig& config = {});

// jaw opening (axis-angle x, radians, positive = open) <- loud * max(opening, floor * mean_opening);
// the other two jaw axes are scaled by `loud`. The envelopes have one value per motion frame
// (UserError otherwise); a negative mean_opening counts as 0.
void apply_jaw_voicing(MotionSequence& motion, const JawVoicing& voicing, double mean_opening);

}  // namespace t2s
