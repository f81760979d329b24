#pragma once
// All of the paper's per-sequence metrics of one (ground truth, generated) pair in one pass
// over the frames, and their summary over a test set. The formulas and conventions are in each
// metric's header and in docs/METRICS.md:
//   LVE, LVE_sq, FVE        vertex-error.h          (global and neck zeroed)
//   Freeze Rate             freeze-rate.h           (face movement, full pose by default)
//   FDD                     upper-face-dynamics.h   (global and neck zeroed)
//   BA                      beat-alignment.h        (landmarks, full pose), needs music beats
//   lip-sync proxy          lip-sync.h              needs the song's frame features
//   subtitle adherence      subtitle-adherence.h    needs the conditioning motion subtitles
//   FID_fm, FID_dfm, SND    motion-fid.h            set-level: MotionFeatureMoments over the set
// Per-pair metrics use the frames both motions have; vertices are computed block by block
// (EvaluationOptions::block_frames), so memory does not grow with the song's length.
//
// Thread-safety: pure functions; several pairs may be evaluated at once.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/core/progress.h"
#include "think2sing/eval/beat-alignment.h"
#include "think2sing/eval/freeze-rate.h"
#include "think2sing/eval/lip-articulation.h"
#include "think2sing/eval/lip-sync.h"
#include "think2sing/eval/motion-fid.h"
#include "think2sing/eval/subtitle-adherence.h"
#include "think2sing/eval/upper-face-dynamics.h"
#include "think2sing/eval/vertex-error.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

// What the song provides; a metric whose input is null is left out (its field stays nullopt).
struct EvaluationInputs {
  const std::vector<double>* music_beats_s = nullptr;      // BA: beat times, seconds
  const FrameFeatures* features = nullptr;                 // lip-sync proxy: loudness_dbfs
  const std::vector<MotionSubtitle>* subtitles = nullptr;  // adherence: the conditioning subtitles
  const std::vector<LabelledPhone>* phones = nullptr;      // lip metrics: the sung phones (e.g. meta.json's)
};

struct EvaluationOptions {
  FreezeRateOptions freeze;
  BeatAlignmentOptions beat;
  LipSyncOptions lip_sync;
  SubtitleAdherenceOptions adherence;
  bool references = true;          // also the ground truth's own BA, lip-sync r and adherence
  std::size_t block_frames = 256;  // frames per vertex block (~25 MB per motion on t2s-head-v1)
};

struct MetricSet {
  std::size_t gt_frames = 0, generated_frames = 0;
  std::size_t frames = 0;  // compared: min of the two
  VertexErrors vertex;
  FreezeRate freeze;
  UpperFaceDynamics fdd;
  std::optional<double> ba, gt_ba;
  std::optional<double> lip_sync, gt_lip_sync;
  std::optional<SubtitleAdherence> adherence, gt_adherence;
  std::optional<LipMetrics> lips, gt_lips;  // with EvaluationInputs::phones, on a head with ARKit channels
};

// Every per-sequence metric of `generated` against `gt` on `head`. Throws UserError when the
// frame rates differ, a motion is empty, or a motion has more expression coefficients than the
// head. Progress: one step per vertex block and pass, one per annotated motion.
MetricSet evaluate_pair(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                        const EvaluationInputs& inputs = {}, const EvaluationOptions& options = {},
                        const Progress& progress = {});

// A test set's figures. Frame-pooled (as FaceFormer/CodeTalker concatenate the test frames): LVE,
// LVE_sq, FVE (weighted by compared frames) and Freeze Rate (frozen / movement samples, each
// sequence against its own ground-truth threshold). Mean over sequences: FDD (CodeTalker), BA and
// lip-sync r (over the sequences that have them). Adherence: counts summed over sequences.
struct MetricSummary {
  std::size_t sequences = 0, frames = 0;
  double lve_mm = 0.0, lve_sq_mm2 = 0.0, fve_mm = 0.0;
  double freeze_rate_percent = 0.0, gt_freeze_rate_percent = 0.0;
  double fdd_mm2 = 0.0;
  double fdd_paper() const { return 100.0 * fdd_mm2; }
  std::optional<double> ba, gt_ba, lip_sync, gt_lip_sync;
  std::optional<SubtitleAdherence> adherence, gt_adherence;
  // Lip metrics (eval/lip-articulation.h) over the sequences that have them: bilabial closure pooled
  // (closed / all /m b p/), the ratios, aperture r and the JawOpen vowel-peak median as means.
  std::optional<LipMetrics> lips, gt_lips;
  std::optional<MotionFid> fid;  // from the set's MotionFeatureMoments, when given
};

MetricSummary summarize(const std::vector<MetricSet>& pairs, const std::optional<MotionFid>& fid = std::nullopt);

// JSON objects (numbers in the units of the field names: _mm, _mm2, _percent; fdd_paper in the
// paper's 10^-2 scale), for reports and the CLI.
std::string metric_set_json(const MetricSet& metrics);
std::string metric_summary_json(const MetricSummary& summary);

}  // namespace t2s
