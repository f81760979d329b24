#include "think2sing/dataset/importers.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/npz.h"
#include "think2sing/io/text-file.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/motion/rotation.h"

namespace t2s {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFlameId = "flame";

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

fs::path find_file(const fs::path& dir, std::initializer_list<const char*> exts) {
  std::vector<fs::path> hits;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    for (const char* x : exts)
      if (lower_ext(e.path()) == x) hits.push_back(e.path());
  }
  std::sort(hits.begin(), hits.end());
  // Prefer a file named vocal.* or audio.*.
  for (const auto& h : hits) {
    auto stem = h.stem().string();
    if (stem == "vocal" || stem == "audio") return h;
  }
  return hits.empty() ? fs::path() : hits.front();
}

const NpyArray& need(const std::map<std::string, NpyArray>& a, const char* key, const fs::path& file) {
  auto it = a.find(key);
  if (it == a.end()) throw InputError(file.string(), std::string("missing key '") + key + "'");
  return it->second;
}

// Rows of a [T, C] (or [C] for one frame) array.
std::vector<float> rows(const NpyArray& a, std::size_t* t, std::size_t* c, const std::string& ctx) {
  if (a.shape.size() == 1) {
    *t = 1;
    *c = a.shape[0];
  } else if (a.shape.size() == 2) {
    *t = a.shape[0];
    *c = a.shape[1];
  } else {
    throw InputError(ctx, "expected a [T, C] array");
  }
  return a.to_float(ctx);
}

// exp [T, E] + pose [T, 6] (global + jaw) -> motion.
MotionSequence from_exp_pose(const std::vector<float>& exp, std::size_t t, std::size_t e, const std::vector<float>& pose,
                             std::size_t pt, std::size_t pc, double fps, const std::string& ctx) {
  if (pt != t) throw InputError(ctx, "exp has " + std::to_string(t) + " frames, pose " + std::to_string(pt));
  if (pc != 6) throw InputError(ctx, "pose must have 6 columns (global 3 + jaw 3), has " + std::to_string(pc));
  auto m = MotionSequence::zeros(t, e, static_cast<float>(fps), kFlameId);
  m.expression = exp;
  for (std::size_t i = 0; i < t; ++i) {
    for (int k = 0; k < 3; ++k) {
      m.global_pose[3 * i + k] = pose[6 * i + k];
      m.jaw_pose[3 * i + k] = pose[6 * i + 3 + k];
    }
  }
  return m;
}

MotionSequence import_emoca(const fs::path& clip, double fps) {
  std::vector<fs::path> frames;
  for (const auto& e : fs::recursive_directory_iterator(clip)) {
    if (e.is_regular_file() && e.path().filename() == "exp.npy") frames.push_back(e.path().parent_path());
  }
  if (frames.empty()) throw InputError(clip.string(), "no EMOCA frame folders (with exp.npy and pose.npy)");
  std::sort(frames.begin(), frames.end());
  std::vector<float> exp, pose;
  std::size_t e = 0;
  for (const auto& f : frames) {
    auto x = parse_npy(read_binary_file(f / "exp.npy", 1u << 20), (f / "exp.npy").string()).to_float((f / "exp.npy").string());
    if (!fs::exists(f / "pose.npy")) throw InputError(f.string(), "missing pose.npy");
    auto p = parse_npy(read_binary_file(f / "pose.npy", 1u << 20), (f / "pose.npy").string()).to_float((f / "pose.npy").string());
    if (e == 0) e = x.size();
    if (x.size() != e) throw InputError((f / "exp.npy").string(), "has " + std::to_string(x.size()) + " values, earlier frames " + std::to_string(e));
    if (p.size() != 6) throw InputError((f / "pose.npy").string(), "must hold 6 values (global 3 + jaw 3)");
    exp.insert(exp.end(), x.begin(), x.end());
    pose.insert(pose.end(), p.begin(), p.end());
  }
  return from_exp_pose(exp, frames.size(), e, pose, frames.size(), 6, fps, clip.string());
}

fs::path single_npz(const fs::path& clip) {
  fs::path npz = find_file(clip, {".npz"});
  if (npz.empty()) throw InputError(clip.string(), "no .npz motion file");
  return npz;
}

MotionSequence import_diffposetalk(const fs::path& clip, double fps) {
  auto file = single_npz(clip);
  auto a = read_npz(file);
  std::size_t t, e, pt, pc;
  auto exp = rows(need(a, "exp", file), &t, &e, file.string() + ":exp");
  auto pose = rows(need(a, "pose", file), &pt, &pc, file.string() + ":pose");
  return from_exp_pose(exp, t, e, pose, pt, pc, fps, file.string());
}

MotionSequence import_smplx(const fs::path& clip, double fps) {
  auto file = single_npz(clip);
  auto a = read_npz(file);
  std::size_t t, e, pt, pc;
  auto exp = rows(need(a, "expressions", file), &t, &e, file.string() + ":expressions");
  auto poses = rows(need(a, "poses", file), &pt, &pc, file.string() + ":poses");
  if (pt != t) throw InputError(file.string(), "expressions has " + std::to_string(t) + " frames, poses " + std::to_string(pt));
  if (pc < 69) throw InputError(file.string(), "poses must have at least 69 columns (SMPL-X layout), has " + std::to_string(pc));
  for (const char* key : {"mocap_frame_rate", "mocap_framerate"}) {
    if (auto it = a.find(key); it != a.end() && it->second.size() == 1) fps = it->second.to_double(key)[0];
  }
  auto m = MotionSequence::zeros(t, e, static_cast<float>(fps), kFlameId);
  m.expression = exp;
  for (std::size_t i = 0; i < t; ++i) {
    const float* p = &poses[i * pc];
    auto neck = compose_axis_angle({p[36], p[37], p[38]}, {p[45], p[46], p[47]});
    for (int k = 0; k < 3; ++k) {
      m.global_pose[3 * i + k] = p[k];
      m.jaw_pose[3 * i + k] = p[66 + k];
      m.neck_pose[3 * i + k] = neck[k];
    }
  }
  return m;
}

}  // namespace

ImportSummary import_corpus(const ImportOptions& o) {
  static const std::vector<std::string> formats = {"emoca", "diffposetalk", "smplx", "generic"};
  if (std::find(formats.begin(), formats.end(), o.format) == formats.end()) throw UserError("unknown import format '" + o.format + "'");
  if (!fs::is_directory(o.source)) throw InputError(o.source.string(), "not a directory");
  std::vector<fs::path> clips;
  for (const auto& e : fs::directory_iterator(o.source))
    if (e.is_directory() && e.path().filename().string()[0] != '.') clips.push_back(e.path());
  std::sort(clips.begin(), clips.end());
  if (clips.empty()) throw InputError(o.source.string(), "holds no clip folders");
  fs::create_directories(o.output);
  ImportSummary summary;
  for (const auto& clip : clips) {
    const std::string name = clip.filename().string();
    const fs::path tmp = o.output / ("." + name + ".tmp");
    try {
      fs::path audio = find_file(clip, {".wav", ".flac", ".mp3", ".ogg"});
      if (audio.empty()) throw InputError(clip.string(), "no audio file (.wav, .flac, .mp3, .ogg)");
      MotionSequence m;
      if (o.format == "emoca") m = import_emoca(clip, o.fps);
      else if (o.format == "diffposetalk") m = import_diffposetalk(clip, o.fps);
      else if (o.format == "smplx") m = import_smplx(clip, o.fps);
      else m = read_motion(clip / "motion.npz");
      fs::remove_all(tmp);
      fs::create_directories(tmp);
      write_motion(tmp / "motion.npz", m);
      fs::copy_file(audio, tmp / ("audio" + lower_ext(audio)));
      fs::path lyrics = find_file(clip, {".lrc", ".srt", ".txt"});
      if (!lyrics.empty()) fs::copy_file(lyrics, tmp / ("lyrics" + lower_ext(lyrics)));
      nlohmann::json meta = nlohmann::json::object();
      if (fs::exists(clip / "meta.json")) meta = nlohmann::json::parse(read_text_file(clip / "meta.json"));
      meta["song_id"] = meta.value("song_id", name);
      meta["singer_id"] = meta.value("singer_id", std::string("unknown"));
      meta["imported_from"] = o.format;
      meta["source"] = fs::absolute(clip).string();
      write_file_atomic(tmp / "meta.json", meta.dump(1) + "\n");
      fs::remove_all(o.output / name);
      fs::rename(tmp, o.output / name);
      ++summary.imported;
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove_all(tmp, ec);
      summary.failed.push_back(name + ": " + e.what());
      log_warn("clip '{}' not imported: {}", name, e.what());
    }
  }
  return summary;
}

}  // namespace t2s
