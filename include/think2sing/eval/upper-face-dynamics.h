#pragma once
// Upper-face Dynamics Deviation, FDD (CodeTalker, Xing et al. 2023; paper §Metrics, emotional
// expressiveness). Vertices posed with the global and neck pose zeroed (CodeTalker's VOCASET and
// BIWI meshes are registered, without head motion; the jaw stays), x_{t,v} in mm, template
// x^0_v the head's neutral mesh, U = region(kForehead) ∪ region(kEyeRegion) (CodeTalker's
// upper_map: FLAME's eye_region + forehead masks), std the population standard deviation over
// the T frames (np.std, ddof 0):
//
//   dyn(x)  = 1/|U| sum_{v in U} std_t( || x_{t,v} - x^0_v ||_2^2 )             mm^2
//   FDD     = dyn(x_gt) - dyn(x_gen)      per sequence, signed (> 0: less upper-face motion than
//             the ground truth); a set's FDD is the mean over its sequences.
//
// Units: the quantity is a std of squared distances, mm^2. The paper reports FDD "in 10^-2 mm";
// we take that as the mm^2 value divided by 10^-2, i.e. fdd_paper = 100 * fdd_mm2.
// Thread-safety: pure functions; an accumulator is not shared between threads.
#include <cstddef>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

// U, sorted and unique.
std::vector<int> upper_face_vertices(const HeadModel& head);

// dyn(x) from blocks of one motion's frames.
class UpperFaceDynamicsAccumulator {
 public:
  explicit UpperFaceDynamicsAccumulator(const HeadModel& head);
  // vertices [frames * V * 3], metres, pose zeroed as above.
  void add(const float* vertices, std::size_t frames);
  std::size_t frames() const { return frames_; }
  double dynamics_mm2() const;

 private:
  std::vector<int> upper_;
  std::vector<float> template_;  // [|U| * 3], metres
  std::size_t stride_ = 0;
  std::size_t frames_ = 0;
  std::vector<double> shift_, sum_, sum_sq_;  // per vertex, of ||x - x0||^2 - shift in mm^2
};

struct UpperFaceDynamics {
  std::size_t frames = 0;
  double gt_mm2 = 0.0;         // dyn(x_gt)
  double generated_mm2 = 0.0;  // dyn(x_gen)
  double fdd_mm2 = 0.0;        // gt_mm2 - generated_mm2
  double fdd_paper() const { return 100.0 * fdd_mm2; }  // the paper's "10^-2 mm" scale
};

// Over the frames both motions have. Throws UserError when the frame rates differ.
UpperFaceDynamics upper_face_dynamics_deviation(const HeadModel& head, const MotionSequence& gt,
                                                const MotionSequence& generated, std::size_t block_frames = 256);

}  // namespace t2s
