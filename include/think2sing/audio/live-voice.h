#pragma once
// Is this a live voice, and where does it sing? Two cues from the pitch track of the voice's own
// features (a vocal stem, or the vocal estimate of a mix: vocal-separation.h) that tell a singer's
// frames from a band's under the same loudness and pitch:
//
//   liveliness   how much a voice's pitch wavers inside its notes (the standard deviation of the
//                pitch, in semitones, around a straight line through each note; the median over
//                the song's notes). A singer's vibrato, scoops and drift give 0.086-0.305 on the
//                eight real recordings of tests/data/real/ (through the vocal estimate); Festival's
//                notes are level (0.009-0.033 on 30 of the synthetic corpus's test songs, through
//                the vocal estimate of their mix), and so are a keyboard's or a brass section's.
//   moving share per frame, the share of frames within +- half_window_s whose pitch moved by
//                moving_min_st..moving_max_st semitones from the frame before: near 1 where a live
//                voice sings, near 0 on an instrument's level notes.
//
// The moving share only means "a voice" for a live voice: on a level-pitched one (Festival, a
// hard pitch correction) it would silence the singer. live_weight() says how far to trust it.
// docs/MODEL.md ("The jaw under a band: a live voice's pitch") measures both.
#include <vector>

#include "think2sing/audio/frame-features.h"

namespace t2s {

struct LiveVoiceConfig {
  double loud_below_peak_db = 12.0;  // a note's frames lie within this of the voice's 95th-percentile loudness
  double note_break_st = 0.7;        // a pitch step this large (semitones) starts a new note
  double note_min_s = 0.25;          // shorter notes are not measured
  int min_notes = 2;                 // fewer measured notes: liveliness 0 (no evidence)
  double level_st = 0.04;            // liveliness at or under this: a level voice (weight 0) ...
  double live_st = 0.07;             // ... at or over this: a live one (weight 1); linear between
  double half_window_s = 0.25;       // the moving share's window, each side
  double moving_min_st = 0.03;       // a frame-to-frame pitch step in [min, max) semitones is "moving"
  double moving_max_st = 1.0;
};

// Median detrended pitch deviation of the voice's notes, semitones (0 when fewer than min_notes).
double pitch_liveliness(const FrameFeatures& voice, const LiveVoiceConfig& config = {});

// In [0, 1]: 0 for a level voice, 1 for a live one (see LiveVoiceConfig::level_st, live_st).
double live_weight(double liveliness, const LiveVoiceConfig& config = {});

// [T] in [0, 1]: the moving share of each frame (frames outside the song count as not moving).
std::vector<float> pitch_moving_share(const FrameFeatures& voice, const LiveVoiceConfig& config = {});

}  // namespace t2s
