#pragma once
// A lip-sync proxy that needs no ground truth: how well mouth opening follows vocal loudness.
//
//   o_t = || l62_t - l66_t ||_2   inner-lip gap (iBUG-68 landmarks 62 and 66, the midpoints of the
//         upper and lower inner lip), landmarks of the head with global and neck pose zeroed, mm
//   a_t = max(loudness_dbfs(k(t)), floor)   the frame features' loudness at the motion frame's time,
//         k(t) = round(t / fps_motion * fps_features); the floor (-60 dBFS) keeps digital silence
//         (-120 dBFS) from dominating
//   r   = Pearson correlation of (o_t, a_t) over the frames both cover; 0 when either is constant.
//
// Singers open the mouth on loud, sustained vowels, so r is positive for real singing and near 0
// for motion unrelated to the voice; it rewards following the loudness envelope, not articulating
// phonemes, so it complements LVE rather than replacing it. Compare with the ground truth's own r.
// Thread-safety: pure functions.
#include <cstddef>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

struct LipSyncOptions {
  double loudness_floor_dbfs = -60.0;
};

// o_t of the first `frames` frames (all when 0), mm.
std::vector<double> mouth_opening_mm(const HeadModel& head, const MotionSequence& motion, std::size_t frames = 0,
                                     std::size_t block_frames = 256);

// Pearson correlation over the common length of a and b; 0 for fewer than 2 values or a constant.
double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b);

// r of a mouth-opening curve at `motion_fps` against the features' loudness.
double lip_sync_correlation(const std::vector<double>& opening_mm, double motion_fps, const FrameFeatures& features,
                            const LipSyncOptions& options = {});
double lip_sync_correlation(const HeadModel& head, const MotionSequence& motion, const FrameFeatures& features,
                            const LipSyncOptions& options = {});

}  // namespace t2s
