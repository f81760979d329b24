#include "think2sing/head/head-model.h"

#include <algorithm>
#include <map>
#include <mutex>

#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/head/flame-loader.h"
#include "think2sing/head/ict-head.h"

namespace t2s {
namespace {

// Frames per work item of the parallel sequence evaluation.
constexpr std::size_t kFramesPerTask = 64;

void check_expressions(const HeadModel& head, const MotionSequence& motion) {
  if (motion.num_expressions > head.num_expressions()) {
    throw UserError("the motion has " + std::to_string(motion.num_expressions) + " expression coefficients but head '" +
                    head.id() + "' has " + std::to_string(head.num_expressions()));
  }
}

// Runs fn(begin, end) over [0, frames) in blocks on all cores; rethrows the first exception.
template <typename Fn>
void parallel_blocks(std::size_t frames, Fn fn) {
  const std::size_t tasks = (frames + kFramesPerTask - 1) / kFramesPerTask;
  parallel_for(tasks, resolve_worker_count(0), [&](std::size_t t, int) {
    fn(t * kFramesPerTask, std::min(frames, (t + 1) * kFramesPerTask));
  });
}

}  // namespace

std::string_view head_region_name(HeadRegion r) {
  switch (r) {
    case HeadRegion::kLips: return "lips";
    case HeadRegion::kFace: return "face";
    case HeadRegion::kForehead: return "forehead";
    case HeadRegion::kEyeRegion: return "eye_region";
    case HeadRegion::kEyebrows: return "eyebrows";
    case HeadRegion::kMouth: return "mouth";
    case HeadRegion::kNose: return "nose";
    case HeadRegion::kNeck: return "neck";
  }
  return "unknown";
}

void HeadModel::landmarks68(const float* vertices, float* out) const {
  const auto& emb = landmark_embedding();
  const auto& f = faces();
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    const auto& tri = f[static_cast<std::size_t>(emb.face[l])];
    const auto& w = emb.barycentric[l];
    for (int c = 0; c < 3; ++c) {
      out[l * 3 + c] = w[0] * vertices[tri[0] * 3 + c] + w[1] * vertices[tri[1] * 3 + c] + w[2] * vertices[tri[2] * 3 + c];
    }
  }
}

HeadPose HeadModel::frame_pose(const MotionSequence& motion, std::size_t t, SequenceOptions options) {
  HeadPose pose;
  for (int c = 0; c < 3; ++c) {
    pose.jaw[c] = motion.jaw_pose[t * 3 + c];
    if (!options.zero_neck && motion.neck_pose.size() == motion.jaw_pose.size()) pose.neck[c] = motion.neck_pose[t * 3 + c];
    if (!options.zero_global && motion.global_pose.size() == motion.jaw_pose.size()) pose.global[c] = motion.global_pose[t * 3 + c];
  }
  return pose;
}

void HeadModel::evaluate_frames(const MotionSequence& motion, SequenceOptions options, std::size_t begin,
                                std::size_t end, float* out) const {
  const std::size_t v = num_vertices(), e = motion.num_expressions;
  for (std::size_t t = begin; t < end; ++t) {
    vertices(frame_pose(motion, t, options), motion.expression.data() + t * e, e, nullptr, 0, out + (t - begin) * v * 3);
  }
}

std::vector<float> HeadModel::sequence_vertices(const MotionSequence& motion, SequenceOptions options) const {
  return sequence_vertices(motion, options, 0, motion.frames());
}

std::vector<float> HeadModel::sequence_vertices(const MotionSequence& motion, SequenceOptions options, std::size_t begin,
                                                std::size_t end) const {
  check_expressions(*this, motion);
  end = std::min(end, motion.frames());
  if (begin >= end) return {};
  const std::size_t v = num_vertices();
  std::vector<float> out((end - begin) * v * 3);
  parallel_blocks(end - begin, [&](std::size_t b, std::size_t e) {
    evaluate_frames(motion, options, begin + b, begin + e, out.data() + b * v * 3);
  });
  return out;
}

std::vector<float> HeadModel::sequence_landmarks(const MotionSequence& motion, SequenceOptions options) const {
  check_expressions(*this, motion);
  const std::size_t frames = motion.frames(), v = num_vertices();
  std::vector<float> out(frames * kNumLandmarks * 3);
  // Vertices live only per block, so memory stays at one block per worker.
  parallel_blocks(frames, [&](std::size_t b, std::size_t e) {
    std::vector<float> verts((e - b) * v * 3);
    evaluate_frames(motion, options, b, e, verts.data());
    for (std::size_t t = b; t < e; ++t) landmarks68(verts.data() + (t - b) * v * 3, out.data() + t * kNumLandmarks * 3);
  });
  return out;
}

std::shared_ptr<const HeadModel> load_head_model(const std::string& spec) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const HeadModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(spec); it != cache.end()) return it->second;
  std::shared_ptr<const HeadModel> head;
  if (spec == kBuiltinHeadId) {
    head = make_builtin_head();
  } else if (spec == kIctHeadId) {
    head = make_ict_head();
  } else if (spec.rfind("flame:", 0) == 0 && spec.size() > 6) {
    head = load_flame_model(spec.substr(6));
  } else {
    throw UserError("unknown head model '" + spec + "': use " + std::string(kIctHeadId) + ", " +
                    std::string(kBuiltinHeadId) + " or flame:PATH.npz");
  }
  cache.emplace(spec, head);
  return head;
}

}  // namespace t2s
