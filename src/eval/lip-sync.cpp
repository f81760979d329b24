#include "think2sing/eval/lip-sync.h"

#include <algorithm>
#include <cmath>

#include "vertex-blocks.h"
#include "think2sing/annotate/face-signals.h"

namespace t2s {

std::vector<double> mouth_opening_mm(const HeadModel& head, const MotionSequence& motion, std::size_t frames,
                                     std::size_t block_frames) {
  if (frames == 0 || frames > motion.frames()) frames = motion.frames();
  std::vector<double> opening;
  opening.reserve(frames);
  const std::size_t stride = head.num_vertices() * 3;
  float lm[kNumLandmarks * 3];
  eval_detail::for_each_vertex_block(head, motion, nullptr, {.zero_global = true, .zero_neck = true}, frames, block_frames,
                                     [&](const float* v, const float*, std::size_t, std::size_t n) {
                                       for (std::size_t t = 0; t < n; ++t) {
                                         head.landmarks68(v + t * stride, lm);
                                         opening.push_back(1000.0 * inner_lip_gap(lm));
                                       }
                                     });
  return opening;
}

double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 2) return 0.0;
  const auto [amin, amax] = std::minmax_element(a.begin(), a.begin() + n);
  const auto [bmin, bmax] = std::minmax_element(b.begin(), b.begin() + n);
  if (*amin == *amax || *bmin == *bmax) return 0.0;  // a constant has no direction to correlate
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= n, mb /= n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    sab += da * db, saa += da * da, sbb += db * db;
  }
  return sab / std::sqrt(saa * sbb);
}

double lip_sync_correlation(const std::vector<double>& opening, double motion_fps, const FrameFeatures& features,
                            const LipSyncOptions& options) {
  std::vector<double> o, a;
  for (std::size_t t = 0; t < opening.size(); ++t) {
    const double k = std::floor(static_cast<double>(t) / motion_fps * features.fps + 0.5);
    if (k < 0 || k >= static_cast<double>(features.loudness_dbfs.size())) break;
    o.push_back(opening[t]);
    a.push_back(std::max<double>(features.loudness_dbfs[static_cast<std::size_t>(k)], options.loudness_floor_dbfs));
  }
  return pearson_correlation(o, a);
}

double lip_sync_correlation(const HeadModel& head, const MotionSequence& motion, const FrameFeatures& features,
                            const LipSyncOptions& options) {
  return lip_sync_correlation(mouth_opening_mm(head, motion), motion.fps, features, options);
}

}  // namespace t2s
