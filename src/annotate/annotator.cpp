#include "think2sing/annotate/annotator.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <tuple>

#include <nlohmann/json.hpp>

#include "event-detectors.h"
#include "think2sing/annotate/face-signals.h"
#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/core/parallel.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace {

// Head rotation in degrees per frame: the rotation vector of R(global) * R(neck).
std::vector<float> head_rotation_degrees(const MotionSequence& m) {
  const std::size_t n = m.frames();
  std::vector<float> out(n * 3);
  for (std::size_t t = 0; t < n; ++t) {
    auto w = compose_axis_angle({m.global_pose[3 * t], m.global_pose[3 * t + 1], m.global_pose[3 * t + 2]},
                                {m.neck_pose[3 * t], m.neck_pose[3 * t + 1], m.neck_pose[3 * t + 2]});
    for (int k = 0; k < 3; ++k) out[3 * t + k] = static_cast<float>(w[k] * 180.0 / M_PI);
  }
  return out;
}

// Landmarks [T*68*3] and region velocities (mean vertex speed per frame, metres/frame) with
// global and neck pose zeroed, evaluated in parallel chunks so memory stays at a few frames.
struct FrameMeasures {
  std::vector<float> landmarks;
  std::vector<float> jaw_reference;  // neutral expression, the frame's jaw (face-signals.h)
  std::vector<float> brow_velocity;
  std::vector<float> mouth_velocity;
};

FrameMeasures measure_frames(const HeadModel& head, const MotionSequence& m, const Progress& progress) {
  const std::size_t n = m.frames(), e = m.num_expressions;
  const auto& brows = head.region(HeadRegion::kEyebrows);
  const auto& mouth = head.region(HeadRegion::kMouth);
  FrameMeasures out;
  out.landmarks.resize(n * kNumLandmarks * 3);
  out.jaw_reference.resize(n * kNumLandmarks * 3);
  std::vector<float> brow_pos(n * brows.size() * 3), mouth_pos(n * mouth.size() * 3);
  const int workers = std::min(resolve_worker_count(0), 8);
  std::vector<std::vector<float>> verts(static_cast<std::size_t>(workers), std::vector<float>(head.num_vertices() * 3));
  std::atomic<std::size_t> done{0};
  constexpr std::size_t kChunk = 64;
  parallel_for((n + kChunk - 1) / kChunk, workers, [&](std::size_t chunk, int worker) {
    const std::size_t c = chunk * kChunk, end = std::min(n, c + kChunk);
    float* v = verts[static_cast<std::size_t>(worker)].data();
    for (std::size_t t = c; t < end; ++t) {
      HeadPose pose;
      std::copy_n(&m.jaw_pose[3 * t], 3, pose.jaw.begin());
      head.vertices(pose, e ? &m.expression[t * e] : nullptr, e, nullptr, 0, v);
      head.landmarks68(v, &out.landmarks[t * kNumLandmarks * 3]);
      for (std::size_t k = 0; k < brows.size(); ++k) std::copy_n(&v[3 * brows[k]], 3, &brow_pos[(t * brows.size() + k) * 3]);
      for (std::size_t k = 0; k < mouth.size(); ++k) std::copy_n(&v[3 * mouth[k]], 3, &mouth_pos[(t * mouth.size() + k) * 3]);
      head.vertices(pose, nullptr, 0, nullptr, 0, v);  // the same jaw, no expression: the AUs' reference
      head.landmarks68(v, &out.jaw_reference[t * kNumLandmarks * 3]);
    }
    const std::size_t d = done.fetch_add(end - c) + (end - c);
    if (worker == 0) progress(static_cast<std::int64_t>(d), static_cast<std::int64_t>(n), "evaluating head");
  });
  progress(static_cast<std::int64_t>(n), static_cast<std::int64_t>(n), "evaluating head");
  auto velocity = [n](const std::vector<float>& pos, std::size_t count) {
    std::vector<float> v(n, 0.0f);
    if (count == 0) return v;
    for (std::size_t t = 1; t < n; ++t) {
      double acc = 0.0;
      for (std::size_t k = 0; k < count; ++k) {
        const float* a = &pos[(t * count + k) * 3];
        const float* b = &pos[((t - 1) * count + k) * 3];
        acc += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      }
      v[t] = static_cast<float>(acc / count);
    }
    if (n > 1) v[0] = v[1];
    return v;
  };
  out.brow_velocity = velocity(brow_pos, brows.size());
  out.mouth_velocity = velocity(mouth_pos, mouth.size());
  return out;
}

// A frame event's interval in seconds, as its subtitle gets it: [begin, end + 1) frames, within the clip.
std::pair<double, double> event_seconds(const annotate_detail::FrameEvent& e, const MotionSequence& motion) {
  const double fps = motion.fps;
  return {e.begin / fps, std::min(motion.duration(), (e.end + 1) / fps)};
}

// Frame events -> timed, described subtitles sorted by start.
std::vector<AnnotatedEvent> to_annotated(std::vector<annotate_detail::FrameEvent> events, const MotionSequence& motion,
                                         const AnnotationOptions& o) {
  std::vector<AnnotatedEvent> out;
  std::uint64_t index = 0;
  for (auto& e : events) {
    AnnotatedEvent a;
    a.meaning = e.meaning;
    a.subtitle.region = e.meaning.region;
    std::tie(a.subtitle.start, a.subtitle.end) = event_seconds(e, motion);
    a.subtitle.description = describe(e.meaning, o.seed * 1000003ull + index++, o.canonical);
    a.measurements = std::move(e.measurements);
    out.push_back(std::move(a));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.subtitle.start < b.subtitle.start; });
  return out;
}

}  // namespace

std::vector<MotionSubtitle> Annotation::subtitles() const {
  std::vector<MotionSubtitle> subs;
  for (const auto& e : events) subs.push_back(e.subtitle);
  return subs;
}

Annotation annotate_motion(const HeadModel& head, const MotionSequence& motion, const AnnotationOptions& o,
                           const Progress& progress) {
  using namespace annotate_detail;
  Annotation result;
  const double fps = motion.fps;
  const std::size_t n = motion.frames();
  result.duration = motion.duration();
  if (n < 2) return result;

  auto frames = measure_frames(head, motion, progress);
  auto signals = measure_face_signals(head, frames.landmarks, frames.jaw_reference, n);
  auto brow_v = smooth(frames.brow_velocity, o.velocity_sigma_frames);
  auto mouth_v = smooth(frames.mouth_velocity, o.velocity_sigma_frames);

  std::vector<FrameEvent> events;
  auto add = [&](std::vector<FrameEvent> v) { events.insert(events.end(), v.begin(), v.end()); };
  add(detect_expression_events(brow_v, signals.au[static_cast<int>(ActionUnit::kAU1)], Region::kEyebrows, MotionKind::kBrowRaise, o));
  add(detect_expression_events(brow_v, signals.au[static_cast<int>(ActionUnit::kAU4)], Region::kEyebrows, MotionKind::kBrowLower, o));
  auto smiles = detect_expression_events(mouth_v, signals.au[static_cast<int>(ActionUnit::kAU12)], Region::kMouth, MotionKind::kSmileSinging, o);
  for (auto& s : smiles) {
    // Smile "during singing" when the lips are parted for a quarter of the interval or more.
    int open = 0;
    for (int t = s.begin; t <= s.end; ++t) open += signals.lip_gap_mm[t] > o.mouth_open_mm;
    double frac = static_cast<double>(open) / (s.end - s.begin + 1);
    s.measurements["lips_parted_fraction"] = frac;
    if (frac < 0.25) s.meaning.kinds = {MotionKind::kSmileClosed};
  }
  add(std::move(smiles));
  add(detect_expression_events(mouth_v, signals.au[static_cast<int>(ActionUnit::kAU15)], Region::kMouth, MotionKind::kFrown, o));
  // A rise and fall within a few frames (a lip twitch) gives an interval shorter than a subtitle
  // may be (subtitle-validator.h): too brief to be an expression, and not a valid subtitle.
  const ValidationRules rules;
  auto too_brief = [&](const FrameEvent& e) {
    const auto [start, end] = event_seconds(e, motion);
    return end - start + 1e-9 < rules.min_duration(e.meaning.region);
  };
  std::erase_if(events, too_brief);
  add(detect_eye_events(signals, fps, o));
  add(detect_neck_events(head_rotation_degrees(motion), fps, o));
  events = resolve_overlaps(std::move(events));
  // What an overlap trimmed may have become too brief.
  std::erase_if(events, [&](const FrameEvent& e) { return e.measurements.contains("trimmed_frames") && too_brief(e); });

  result.events = to_annotated(std::move(events), motion, o);
  return result;
}

Annotation annotate_head_pose(const MotionSequence& motion, const AnnotationOptions& o) {
  using namespace annotate_detail;
  Annotation result;
  result.duration = motion.duration();
  if (motion.frames() < 2) return result;
  result.events = to_annotated(detect_neck_events(head_rotation_degrees(motion), motion.fps, o), motion, o);
  return result;
}

std::string annotation_to_json(const Annotation& a) {
  nlohmann::json j;
  j["duration"] = a.duration;
  j["events"] = nlohmann::json::array();
  for (const auto& e : a.events) {
    nlohmann::json ev;
    ev["region"] = std::string(region_name(e.subtitle.region));
    ev["start"] = e.subtitle.start;
    ev["end"] = e.subtitle.end;
    ev["description"] = e.subtitle.description;
    std::vector<std::string> kinds;
    for (auto k : e.meaning.kinds) kinds.emplace_back(motion_kind_name(k));
    ev["kinds"] = kinds;
    ev["intensity"] = e.meaning.intensity == MotionIntensity::kStrongly ? "strongly"
                      : e.meaning.intensity == MotionIntensity::kSlightly ? "slightly" : "";
    ev["measurements"] = e.measurements;
    j["events"].push_back(std::move(ev));
  }
  return j.dump(2) + "\n";
}

}  // namespace t2s
