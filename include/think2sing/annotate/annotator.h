#pragma once
// Automatic motion-subtitle annotation (supplementary §Motion Subtitle Annotation), implemented
// as written; the measured signals are in annotate/face-signals.h.
//
// Eyebrows and mouth: region velocity curve (mean vertex displacement per frame, neck fixed),
//   candidate boundaries at its local minima, pairs of minima kept when the normalised AU
//   intensity changes by more than tau (0.25); onset/offset at the maximum-velocity frames of the
//   rise and of the fall; "slightly" above 0.25, "strongly" above 0.5. Brows: AU1 (raise) and AU4
//   (lower). Mouth: AU12 (smile; "during singing" when the lips are parted) and AU15 (frown).
// Eyes: eyelid gap against neutral: widen above neutral + 1 mm, squint 4-6 mm, close < 4 mm;
//   states shorter than 0.5 s (blinks) are dropped.
// Neck: head rotation about the three axes; excursions under 10 degrees and actions under 0.5 s
//   are dropped; three or more alternating left/right excursions become "sways to the rhythm";
//   simultaneous axes share one subtitle "The head <x>, <y>, <z>".
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/core/progress.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

// The annotation rules' generation, kept in each dataset clip's record.json so that `dataset build`
// re-annotates clips made by another one. 4: actions on different neck axes share a subtitle only while
// they overlap for half of the shorter one (was: any overlap, so a tilt into the next line's sway made
// one compound over both). 3: an event overlapping a stronger one of its region keeps the
// frames it has alone when they are at least half of it (was: dropped), and an expression's onset is
// searched from the still frames just before its rise (was: from the lowest AU anywhere before it, so
// another expression letting go could start it seconds early). 2: AUs against the frame's jaw with
// a neutral expression and a fixed normaliser (annotate/face-signals.h); 1: against the neutral face, per-clip cap.
inline constexpr int kAnnotatorVersion = 4;

struct AnnotationOptions {
  std::uint64_t seed = 0;          // synonym choice
  bool canonical = false;          // one fixed synonym per meaning
  double au_threshold = 0.25;      // tau: minimum normalised AU change of an expression interval
  double strong_threshold = 0.5;   // above: "strongly"
  double velocity_sigma_frames = 1.5;  // Gaussian smoothing of the region velocity curve
  double min_action_seconds = 0.5;     // eyes and neck
  double neck_min_degrees = 10.0;      // smaller excursions are dropped
  double neck_onset_degrees = 3.0;     // an excursion starts/ends where |angle - baseline| crosses this
  double sway_max_gap_seconds = 0.5;   // alternating excursions closer than this form a sway
  int sway_min_excursions = 3;
  double eye_widen_margin_mm = 1.0;    // widen: gap > neutral + margin
  double eye_squint_max_mm = 6.0;      // squint: [close, squint_max)
  double eye_close_max_mm = 4.0;       // close: gap < close_max
  double mouth_open_mm = 3.0;          // lips parted: inner-lip gap above neutral by more than this
};

struct AnnotatedEvent {
  MotionSubtitle subtitle;
  MotionMeaning meaning;
  std::map<std::string, double> measurements;  // e.g. au_change, peak_degrees, mean_gap_mm
};

struct Annotation {
  double duration = 0.0;  // seconds
  std::vector<AnnotatedEvent> events;
  std::vector<MotionSubtitle> subtitles() const;
};

// Annotates a whole motion sequence with `head` (the motion's own head model). Reports progress
// per frame chunk. Thread-safe (no shared state).
Annotation annotate_motion(const HeadModel& head, const MotionSequence& motion, const AnnotationOptions& options,
                           const Progress& progress = {});

// Neck only (needs no head model: pose parameters suffice), for imported motion whose face model
// the user has not provided.
Annotation annotate_head_pose(const MotionSequence& motion, const AnnotationOptions& options);

// Events with their measurements as JSON text.
std::string annotation_to_json(const Annotation& annotation);

}  // namespace t2s
