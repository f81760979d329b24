#include "think2sing/export/obj-sequence.h"

#include <fmt/format.h>

#include <algorithm>
#include <system_error>
#include <vector>

#include "motion-head-check.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/export/mesh-normals.h"

namespace t2s {
namespace {

// Frames evaluated at once: 64 frames of an 8k-vertex head are 6 MB of vertices.
constexpr std::size_t kBlockFrames = 64;

}  // namespace

std::string obj_frame_name(std::size_t frame) { return fmt::format("frame_{:06d}.obj", frame); }

void write_obj_sequence(const std::filesystem::path& dir, const MotionSequence& motion, const HeadModel& head,
                        const Progress& progress) {
  check_motion_for_head(motion, head);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw UserError(fmt::format("cannot create directory '{}': {}", dir.string(), ec ? ec.message() : "not a directory"));
  }
  const std::size_t frames = motion.frames(), v = head.num_vertices();
  // The faces are the same in every frame.
  std::string faces;
  for (const auto& f : head.faces()) {
    fmt::format_to(std::back_inserter(faces), "f {0}//{0} {1}//{1} {2}//{2}\n", f[0] + 1, f[1] + 1, f[2] + 1);
  }
  progress(0, static_cast<std::int64_t>(frames), "obj");
  // Formatting and writing (each file is fsynced) dominate: one worker per core over each block.
  const int workers = resolve_worker_count(0);
  struct Scratch {
    std::vector<float> normals;
    fmt::memory_buffer text;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(workers));
  for (auto& s : scratch) s.normals.resize(v * 3);
  for (std::size_t b = 0; b < frames; b += kBlockFrames) {
    const std::size_t e = std::min(frames, b + kBlockFrames);
    const std::vector<float> verts = head.sequence_vertices(motion, {}, b, e);
    parallel_for(e - b, workers, [&](std::size_t k, int worker) {
      const std::size_t t = b + k;
      auto& [normals, text] = scratch[static_cast<std::size_t>(worker)];
      const float* p = verts.data() + k * v * 3;
      vertex_normals(p, v, head.faces(), normals.data());
      text.clear();
      fmt::format_to(std::back_inserter(text), "# think2sing head {} frame {} t={:.6f} s\n", head.id(), t,
                     static_cast<double>(t) / motion.fps);
      for (std::size_t i = 0; i < v; ++i) {
        fmt::format_to(std::back_inserter(text), "v {:.6f} {:.6f} {:.6f}\n", p[i * 3], p[i * 3 + 1], p[i * 3 + 2]);
      }
      for (std::size_t i = 0; i < v; ++i) {
        fmt::format_to(std::back_inserter(text), "vn {:.5f} {:.5f} {:.5f}\n", normals[i * 3], normals[i * 3 + 1],
                       normals[i * 3 + 2]);
      }
      text.append(faces.data(), faces.data() + faces.size());
      write_file_atomic(dir / obj_frame_name(t), std::string_view(text.data(), text.size()));
    });
    progress(static_cast<std::int64_t>(e), static_cast<std::int64_t>(frames), "obj");
  }
}

}  // namespace t2s
