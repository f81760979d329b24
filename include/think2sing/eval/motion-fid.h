#pragma once
// FID_fm, FID_dfm and SND (paper §Metrics, temporal coherence and quality), over a set of sequences.
//
// Per frame t of a motion, the parameter vector
//   p_t = [ expression psi_t (E, zero-padded to the head's E), jaw_t (3), neck_t (3) ]
// (expression coefficients as stored, axis-angle radians; global pose excluded: it is camera
// motion, not FLAME's face). Gaussian fits (mean, unbiased covariance) of
//   fm:  { p_t }                       all frames of all sequences of a set
//   dfm: { p_t - p_{t-1} }, t >= 1      within each sequence (never across two sequences)
// for the ground-truth set and for the generated set, then the Fréchet distance
// (frechet-distance.h) of each pair of fits:
//   FID_fm = d^2(fm_gt, fm_gen),  FID_dfm = d^2(dfm_gt, dfm_gen),  SND = FID_fm + FID_dfm.
// A pair's generated motion contributes the frames it has (not cut to the ground truth's length).
//
// Thread-safety: pure functions; an accumulator is not shared between threads while adding.
#include <cstddef>
#include <vector>

#include "think2sing/eval/frechet-distance.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

// Feature moments of one set of motions (add every sequence of the set).
class MotionFeatureMoments {
 public:
  explicit MotionFeatureMoments(std::size_t num_expressions);  // E of the head
  std::size_t dim() const { return num_expressions_ + 6; }
  // Adds the first `frames` frames of `motion` (all when 0). Throws UserError when the motion has
  // more expression coefficients than E.
  void add(const MotionSequence& motion, std::size_t frames = 0);
  void merge(const MotionFeatureMoments& other);
  const GaussianMoments& frames() const { return frames_; }
  const GaussianMoments& deltas() const { return deltas_; }

 private:
  std::size_t num_expressions_;
  GaussianMoments frames_, deltas_;
};

// p_t of one frame [E + 6].
std::vector<double> motion_feature(const MotionSequence& motion, std::size_t t, std::size_t num_expressions);

struct MotionFid {
  std::size_t gt_frames = 0, generated_frames = 0;
  double fid_fm = 0.0;
  double fid_delta_fm = 0.0;
  double snd = 0.0;  // fid_fm + fid_delta_fm
};

// Throws UserError when either set has fewer than 2 frames or 2 deltas, or the dims differ.
MotionFid motion_fid(const MotionFeatureMoments& gt, const MotionFeatureMoments& generated);

// Convenience over whole sets (pairs need not correspond one to one).
MotionFid motion_fid(const std::vector<MotionSequence>& gt, const std::vector<MotionSequence>& generated,
                     std::size_t num_expressions);

}  // namespace t2s
