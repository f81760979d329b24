#include "think2sing/eval/metric-set.h"

#include <nlohmann/json.hpp>

#include "vertex-blocks.h"
#include "think2sing/annotate/face-signals.h"
#include "think2sing/eval/motion-pair.h"

namespace t2s {
namespace {

// Landmarks [n * 68 * 3] of a vertex block, appended to `out`.
void append_landmarks(const HeadModel& head, const float* vertices, std::size_t n, std::vector<float>& out) {
  const std::size_t stride = head.num_vertices() * 3;
  const std::size_t at = out.size();
  out.resize(at + n * kNumLandmarks * 3);
  for (std::size_t t = 0; t < n; ++t) head.landmarks68(vertices + t * stride, out.data() + at + t * kNumLandmarks * 3);
}

void append_openings(const HeadModel& head, const float* vertices, std::size_t n, std::vector<double>& out) {
  std::vector<float> lm;
  append_landmarks(head, vertices, n, lm);
  for (std::size_t t = 0; t < n; ++t) out.push_back(1000.0 * inner_lip_gap(lm.data() + t * kNumLandmarks * 3));
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json adherence_json(const std::optional<SubtitleAdherence>& a) {
  if (!a) return nullptr;
  nlohmann::json j;
  for (Region r : kAllRegions) {
    const auto& c = a->counts[static_cast<std::size_t>(r)];
    j[std::string(region_name(r))] = {{"annotated", c.predicted}, {"conditioning", c.truth}, {"matched", c.matched},
                                      {"precision", c.precision()}, {"recall", c.recall()}, {"f1", c.f1()}};
    if (r == Region::kEyebrows || r == Region::kMouth) {  // the regions with intensity words
      const auto& m = a->intensity[static_cast<std::size_t>(r)];
      nlohmann::json conf;
      for (int asked = 0; asked < 2; ++asked)
        conf[asked ? "strongly" : "slightly"] = {{"none", m[asked][0]}, {"slightly", m[asked][1]}, {"strongly", m[asked][2]}};
      j[std::string(region_name(r))]["intensity"] = conf;
    }
  }
  j["mean_f1"] = optional_json(a->mean_f1());
  j["micro_f1"] = a->micro_f1();
  return j;
}

}  // namespace

MetricSet evaluate_pair(const HeadModel& head, const MotionSequence& gt, const MotionSequence& generated,
                        const EvaluationInputs& inputs, const EvaluationOptions& options, const Progress& progress) {
  MetricSet m;
  m.frames = compared_frames(gt, generated);
  m.gt_frames = gt.frames();
  m.generated_frames = generated.frames();
  const std::size_t frames = m.frames, block = std::max<std::size_t>(1, options.block_frames);
  const bool beats = inputs.music_beats_s != nullptr, features = inputs.features != nullptr;
  const bool full_pass = options.freeze.full_pose || beats;
  const std::size_t blocks = (frames + block - 1) / block;
  const std::int64_t total = static_cast<std::int64_t>(blocks * (full_pass ? 2 : 1)) +
                             (inputs.subtitles ? (options.references ? 2 : 1) : 0);
  std::int64_t step = 0;

  VertexErrorAccumulator vertex(head);
  UpperFaceDynamicsAccumulator dyn_gt(head), dyn_gen(head);
  MovementAccumulator move_gt(head, options.freeze.region), move_gen(head, options.freeze.region);
  std::vector<double> open_gt, open_gen;
  // Pass 1, global and neck zeroed: vertex errors, FDD, mouth opening (and face-only movement).
  eval_detail::for_each_vertex_block(head, gt, &generated, {.zero_global = true, .zero_neck = true}, frames, block,
                                     [&](const float* a, const float* b, std::size_t, std::size_t n) {
                                       vertex.add(a, b, n);
                                       dyn_gt.add(a, n);
                                       dyn_gen.add(b, n);
                                       if (features) {
                                         if (options.references) append_openings(head, a, n, open_gt);
                                         append_openings(head, b, n, open_gen);
                                       }
                                       if (!options.freeze.full_pose) {
                                         move_gt.add(a, n);
                                         move_gen.add(b, n);
                                       }
                                       progress(++step, total, "metrics");
                                     });
  // Pass 2, full pose: movement and the landmarks of BA.
  std::vector<float> lm_gt, lm_gen;
  if (full_pass) {
    eval_detail::for_each_vertex_block(head, gt, &generated, {}, frames, block,
                                       [&](const float* a, const float* b, std::size_t, std::size_t n) {
                                         if (options.freeze.full_pose) {
                                           move_gt.add(a, n);
                                           move_gen.add(b, n);
                                         }
                                         if (beats) {
                                           if (options.references) append_landmarks(head, a, n, lm_gt);
                                           append_landmarks(head, b, n, lm_gen);
                                         }
                                         progress(++step, total, "metrics");
                                       });
  }

  m.vertex = vertex.result();
  m.freeze = freeze_rate(move_gt.movement_mm(), move_gen.movement_mm(), options.freeze);
  m.fdd.frames = frames;
  m.fdd.gt_mm2 = dyn_gt.dynamics_mm2();
  m.fdd.generated_mm2 = dyn_gen.dynamics_mm2();
  m.fdd.fdd_mm2 = m.fdd.gt_mm2 - m.fdd.generated_mm2;
  const double fps = generated.fps;
  if (beats) {
    const auto& music = *inputs.music_beats_s;
    m.ba = beat_alignment(motion_beat_frames(lm_gen, frames, options.beat), music, fps, options.beat);
    if (options.references) m.gt_ba = beat_alignment(motion_beat_frames(lm_gt, frames, options.beat), music, fps, options.beat);
  }
  if (features) {
    m.lip_sync = lip_sync_correlation(open_gen, fps, *inputs.features, options.lip_sync);
    if (options.references) m.gt_lip_sync = lip_sync_correlation(open_gt, fps, *inputs.features, options.lip_sync);
  }
  if (inputs.phones && !inputs.phones->empty() && generated.expression_index("mouthClose") >= 0 &&
      gt.expression_index("mouthClose") >= 0) {
    m.lips = lip_metrics(generated, *inputs.phones);
    if (options.references) m.gt_lips = lip_metrics(gt, *inputs.phones);
  }
  if (inputs.subtitles) {
    m.adherence = subtitle_adherence(head, generated, *inputs.subtitles, options.adherence);
    progress(++step, total, "annotating");
    if (options.references) {
      m.gt_adherence = subtitle_adherence(head, gt, *inputs.subtitles, options.adherence);
      progress(++step, total, "annotating");
    }
  }
  return m;
}

namespace {
// Pooled closure, mean ratios (see MetricSummary::lips).
std::optional<LipMetrics> pool_lips(const std::vector<MetricSet>& pairs, bool gt) {
  std::optional<LipMetrics> out;
  int n = 0;
  for (const auto& p : pairs) {
    const auto& l = gt ? p.gt_lips : p.lips;
    if (!l) continue;
    if (!out) out.emplace();
    out->bilabials += l->bilabials;
    out->closed += l->closed;
    out->rounded_spread += l->rounded_spread;
    out->open_close += l->open_close;
    out->aperture_r += l->aperture_r;
    out->vowel_peak_median += l->vowel_peak_median;
    out->jaw_open_peak_median += l->jaw_open_peak_median;
    ++n;
  }
  if (!out) return out;
  out->bilabial_closure = out->bilabials ? double(out->closed) / out->bilabials : 0.0;
  for (double* v : {&out->rounded_spread, &out->open_close, &out->aperture_r, &out->vowel_peak_median, &out->jaw_open_peak_median})
    *v /= n;
  return out;
}

nlohmann::json lips_json(const std::optional<LipMetrics>& l) {
  if (!l) return nullptr;
  return {{"bilabials", l->bilabials},           {"bilabial_closure", l->bilabial_closure},
          {"rounded_spread", l->rounded_spread}, {"open_close", l->open_close},
          {"aperture_r", l->aperture_r},         {"jaw_open_vowel_peak_median", l->jaw_open_peak_median}};
}
}  // namespace

MetricSummary summarize(const std::vector<MetricSet>& pairs, const std::optional<MotionFid>& fid) {
  MetricSummary s;
  s.sequences = pairs.size();
  s.fid = fid;
  std::size_t movement = 0, frozen = 0, gt_frozen = 0;
  double lve = 0, lve_sq = 0, fve = 0, fdd = 0;
  auto add_mean = [](std::optional<double>& sum, int& count, const std::optional<double>& v) {
    if (!v) return;
    sum = sum.value_or(0.0) + *v;
    ++count;
  };
  int ba_n = 0, gt_ba_n = 0, lip_n = 0, gt_lip_n = 0;
  auto add_counts = [](std::optional<SubtitleAdherence>& sum, const std::optional<SubtitleAdherence>& a) {
    if (!a) return;
    if (!sum) sum.emplace();
    *sum += *a;
  };
  for (const auto& p : pairs) {
    const double n = static_cast<double>(p.vertex.frames);
    s.frames += p.vertex.frames;
    lve += p.vertex.lve_mm * n;
    lve_sq += p.vertex.lve_sq_mm2 * n;
    fve += p.vertex.fve_mm * n;
    movement += p.freeze.frames;
    frozen += p.freeze.frozen;
    gt_frozen += p.freeze.gt_frozen;
    fdd += p.fdd.fdd_mm2;
    add_mean(s.ba, ba_n, p.ba);
    add_mean(s.gt_ba, gt_ba_n, p.gt_ba);
    add_mean(s.lip_sync, lip_n, p.lip_sync);
    add_mean(s.gt_lip_sync, gt_lip_n, p.gt_lip_sync);
    add_counts(s.adherence, p.adherence);
    add_counts(s.gt_adherence, p.gt_adherence);
  }
  if (s.frames) {
    s.lve_mm = lve / s.frames;
    s.lve_sq_mm2 = lve_sq / s.frames;
    s.fve_mm = fve / s.frames;
  }
  if (movement) {
    s.freeze_rate_percent = 100.0 * frozen / movement;
    s.gt_freeze_rate_percent = 100.0 * gt_frozen / movement;
  }
  if (s.sequences) s.fdd_mm2 = fdd / s.sequences;
  if (s.ba) *s.ba /= ba_n;
  if (s.gt_ba) *s.gt_ba /= gt_ba_n;
  if (s.lip_sync) *s.lip_sync /= lip_n;
  if (s.gt_lip_sync) *s.gt_lip_sync /= gt_lip_n;
  s.lips = pool_lips(pairs, false);
  s.gt_lips = pool_lips(pairs, true);
  return s;
}

std::string metric_set_json(const MetricSet& m) {
  nlohmann::json j = {
      {"frames", m.frames},
      {"gt_frames", m.gt_frames},
      {"generated_frames", m.generated_frames},
      {"lve_mm", m.vertex.lve_mm},
      {"lve_sq_mm2", m.vertex.lve_sq_mm2},
      {"fve_mm", m.vertex.fve_mm},
      {"freeze_rate_percent", m.freeze.rate_percent},
      {"gt_freeze_rate_percent", m.freeze.gt_rate_percent},
      {"freeze_threshold_mm", m.freeze.threshold_mm},
      {"fdd_mm2", m.fdd.fdd_mm2},
      {"fdd_paper", m.fdd.fdd_paper()},
      {"upper_face_dynamics_gt_mm2", m.fdd.gt_mm2},
      {"upper_face_dynamics_generated_mm2", m.fdd.generated_mm2},
      {"ba", optional_json(m.ba)},
      {"gt_ba", optional_json(m.gt_ba)},
      {"lip_sync_r", optional_json(m.lip_sync)},
      {"gt_lip_sync_r", optional_json(m.gt_lip_sync)},
      {"adherence", adherence_json(m.adherence)},
      {"gt_adherence", adherence_json(m.gt_adherence)},
      {"lips", lips_json(m.lips)},
      {"gt_lips", lips_json(m.gt_lips)},
  };
  return j.dump(2);
}

std::string metric_summary_json(const MetricSummary& s) {
  nlohmann::json j = {
      {"sequences", s.sequences},
      {"frames", s.frames},
      {"lve_mm", s.lve_mm},
      {"lve_sq_mm2", s.lve_sq_mm2},
      {"fve_mm", s.fve_mm},
      {"freeze_rate_percent", s.freeze_rate_percent},
      {"gt_freeze_rate_percent", s.gt_freeze_rate_percent},
      {"fdd_mm2", s.fdd_mm2},
      {"fdd_paper", s.fdd_paper()},
      {"ba", optional_json(s.ba)},
      {"gt_ba", optional_json(s.gt_ba)},
      {"lip_sync_r", optional_json(s.lip_sync)},
      {"gt_lip_sync_r", optional_json(s.gt_lip_sync)},
      {"adherence", adherence_json(s.adherence)},
      {"gt_adherence", adherence_json(s.gt_adherence)},
      {"lips", lips_json(s.lips)},
      {"gt_lips", lips_json(s.gt_lips)},
  };
  if (s.fid) {
    j["fid_fm"] = s.fid->fid_fm;
    j["fid_delta_fm"] = s.fid->fid_delta_fm;
    j["snd"] = s.fid->snd;
  } else {
    j["fid_fm"] = j["fid_delta_fm"] = j["snd"] = nullptr;
  }
  return j.dump(2);
}

}  // namespace t2s
