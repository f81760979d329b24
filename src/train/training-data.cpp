#include "think2sing/train/training-data.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "think2sing/core/error.h"
#include "think2sing/core/quantile.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/intensity/motion-intensity.h"
#include "think2sing/io/npz.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

namespace fs = std::filesystem;

std::uint64_t step_seed(std::uint64_t seed, std::int64_t step) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(step) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<MotionSubtitle> lyric_line_subtitles(const ClipRecord& record) {
  std::vector<MotionSubtitle> out;
  for (const LineRecord& line : record.lines)
    for (Region r : kAllRegions) out.push_back({line.start, line.end, r, line.text, 0});
  return out;
}

namespace {
// The arrays of a clip's intensity.npz `file`, already read.
std::vector<float> amplitude_of(const std::map<std::string, NpyArray>& npz, const fs::path& file) {
  const auto it = npz.find("amplitude");
  if (it == npz.end() || it->second.shape.size() != 2 || it->second.shape[1] != kIntensityDims)
    throw InputError(file.string(), "needs 'amplitude' float32 [T, 42]");
  return it->second.to_float(file.string());
}
std::vector<float> displacement_of(const std::map<std::string, NpyArray>& npz, const fs::path& file) {
  const auto it = npz.find("displacement");
  if (it == npz.end()) return {};
  if (it->second.shape.size() != 2 || it->second.shape[1] != kSignedIntensityDims)
    throw InputError(file.string(), "needs 'displacement' float32 [T, 84]");
  auto d = it->second.to_float(file.string());
  for (float v : d)
    if (!std::isfinite(v)) throw InputError(file.string(), "'displacement' holds a non-finite value");
  return d;
}
}  // namespace

std::vector<TrainingClip> load_training_clips(const fs::path& data_dir, const std::string& split, ModelVariant variant) {
  std::vector<TrainingClip> out;
  for (const std::string& name : dataset_clips(data_dir, split)) {
    const fs::path dir = data_dir / "clips" / name;
    TrainingClip c;
    c.name = name;
    FrameFeatures f = read_frame_features(dir / "features.t2sf");
    c.fps = f.fps;
    const ClipRecord rec = read_clip_record(dir / "record.json");
    c.audio = audio_channels(f, rec.beats);
    const fs::path intensity_file = dir / "intensity.npz";
    const auto intensity = read_npz(intensity_file);  // once for both proxies
    c.amplitude = amplitude_of(intensity, intensity_file);
    c.displacement = displacement_of(intensity, intensity_file);
    MotionSequence m = read_motion(dir / "motion.npz");
    c.num_expressions = m.num_expressions;
    c.expression_names = m.expression_names;
    c.head_model = m.head_model;
    const std::size_t T = std::min({f.frames(), c.amplitude.size() / kIntensityDims, m.frames()});
    c.frames = T;
    c.audio.resize(T * kInputChannels);
    c.amplitude.resize(T * kIntensityDims);
    if (!c.displacement.empty()) {
      if (c.displacement.size() / kSignedIntensityDims < T)
        throw InputError((dir / "intensity.npz").string(), "'displacement' has fewer frames than 'amplitude'");
      c.displacement.resize(T * kSignedIntensityDims);
    }
    c.neck.assign(m.neck_pose.begin(), m.neck_pose.begin() + static_cast<std::ptrdiff_t>(T * 3));
    const std::size_t E = m.num_expressions, M = E + 3;
    c.motion.resize(T * M);
    for (std::size_t k = 0; k < T; ++k) {
      std::copy_n(m.expression.data() + k * E, E, c.motion.data() + k * M);
      std::copy_n(m.jaw_pose.data() + k * 3, 3, c.motion.data() + k * M + E);
    }
    if (variant == ModelVariant::kLyricsSub) {
      c.subtitles = lyric_line_subtitles(rec);
    } else if (variant != ModelVariant::kNoSub && variant != ModelVariant::kRegression) {
      c.subtitles = load_motion_subtitles(dir / "subtitles.srt");
    }
    if (!out.empty() && out.front().num_expressions != c.num_expressions)
      throw InputError(dir.string(), "clips use different head models (expression counts differ)");
    out.push_back(std::move(c));
  }
  return out;
}


std::vector<float> read_clip_amplitude(const std::filesystem::path& clip_dir) {
  const auto file = clip_dir / "intensity.npz";
  return amplitude_of(read_npz(file), file);
}

std::vector<float> read_clip_displacement(const std::filesystem::path& clip_dir) {
  const auto file = clip_dir / "intensity.npz";
  return displacement_of(read_npz(file), file);
}

std::vector<float> read_clip_proxy(const std::filesystem::path& clip_dir, int arch) {
  if (arch < 2) return read_clip_amplitude(clip_dir);
  auto d = read_clip_displacement(clip_dir);
  if (d.empty())
    throw InputError((clip_dir / "intensity.npz").string(),
                     "has no 'displacement' (the signed proxy): rebuild the dataset with this version's `dataset build`");
  return d;
}

void window_signed_intensity(const TrainingClip& clip, int s, int L, const std::vector<float>& scale, float* values) {
  const float* d = clip.displacement.data() + static_cast<std::size_t>(s) * kSignedIntensityDims;
  for (std::size_t i = 0; i < static_cast<std::size_t>(L) * kSignedIntensityDims; ++i) values[i] = d[i] / scale[i % kSignedIntensityDims];
}

void window_intensity(const TrainingClip& clip, int s, int L, float* values, float* min, float* max) {
  const MotionIntensitySequence w =
      normalise_intensity(clip.amplitude.data() + static_cast<std::size_t>(s) * kIntensityDims, static_cast<std::size_t>(L));
  std::copy(w.values.begin(), w.values.end(), values);
  std::copy(w.min.begin(), w.min.end(), min);
  std::copy(w.max.begin(), w.max.end(), max);
}

NormStats compute_norm_stats(const std::vector<TrainingClip>& clips, int window) {
  if (clips.empty()) throw UserError("the dataset has no training clips");
  auto stats = [&](auto member, std::size_t width, std::vector<float>& mean, std::vector<float>& sd) {
    std::vector<double> s(width, 0.0), s2(width, 0.0);
    double n = 0;
    for (const TrainingClip& c : clips) {
      const std::vector<float>& v = c.*member;
      for (std::size_t k = 0; k < c.frames; ++k)
        for (std::size_t j = 0; j < width; ++j) {
          const double x = v[k * width + j];
          s[j] += x;
          s2[j] += x * x;
        }
      n += static_cast<double>(c.frames);
    }
    mean.resize(width);
    sd.resize(width);
    for (std::size_t j = 0; j < width; ++j) {
      const double m = s[j] / std::max(n, 1.0);
      mean[j] = static_cast<float>(m);
      sd[j] = static_cast<float>(std::max(1e-3, std::sqrt(std::max(0.0, s2[j] / std::max(n, 1.0) - m * m))));
    }
  };
  NormStats st;
  stats(&TrainingClip::audio, kInputChannels, st.audio_mean, st.audio_std);
  stats(&TrainingClip::neck, 3, st.neck_mean, st.neck_std);
  stats(&TrainingClip::motion, clips.front().num_expressions + 3, st.motion_mean, st.motion_std);
  std::vector<double> range(84, 0.0);
  double n = 0;
  std::vector<float> values(static_cast<std::size_t>(window) * kIntensityDims), lo(42), hi(42);
  for (const TrainingClip& c : clips)
    for (int s = 0; s + window <= static_cast<int>(c.frames); s += window) {
      window_intensity(c, s, window, values.data(), lo.data(), hi.data());
      for (int l = 0; l < 42; ++l) {
        range[l] += lo[l];
        range[42 + l] += hi[l];
      }
      n += 1;
    }
  st.range_mean.resize(84);
  for (int j = 0; j < 84; ++j) st.range_mean[j] = static_cast<float>(range[j] / std::max(n, 1.0));
  if (std::all_of(clips.begin(), clips.end(), [](const TrainingClip& c) { return !c.displacement.empty(); })) {
    std::vector<float> all;
    for (const TrainingClip& c : clips) all.insert(all.end(), c.displacement.begin(), c.displacement.end());
    st.intensity_scale = signed_intensity_scale(all);
  }
  st.neck_p99 = neck_p99(clips);
  return st;
}

std::vector<float> neck_p99(const std::vector<TrainingClip>& clips) {
  std::vector<float> neck;
  for (const TrainingClip& c : clips) neck.insert(neck.end(), c.neck.begin(), c.neck.begin() + static_cast<std::ptrdiff_t>(3 * c.frames));
  if (neck.empty()) return {};
  std::vector<float> out = column_abs_quantile(neck, 3, 0.99);
  for (float& v : out) v = std::max(v, 1e-3f);  // a corpus without neck motion still gets a (tiny) positive knee
  return out;
}

std::vector<WindowRef> sample_windows(const std::vector<TrainingClip>& clips, int window, int count,
                                      std::uint64_t seed, std::int64_t step) {
  std::vector<int> usable;
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (static_cast<int>(clips[i].frames) >= window) usable.push_back(static_cast<int>(i));
  if (usable.empty())
    throw UserError("no training clip has " + std::to_string(window) + " frames: lower --window");
  std::mt19937_64 rng(step_seed(seed, step));
  std::vector<WindowRef> out;
  for (int b = 0; b < count; ++b) {
    const int c = usable[rng() % usable.size()];
    const int span = static_cast<int>(clips[c].frames) - window + 1;
    out.push_back({c, static_cast<int>(rng() % static_cast<std::uint64_t>(span))});
  }
  return out;
}

std::vector<WindowRef> evaluation_windows(const std::vector<TrainingClip>& clips, int window, int max_windows) {
  std::vector<WindowRef> out;
  for (int k = 0; static_cast<int>(out.size()) < max_windows; ++k) {
    bool any = false;
    for (std::size_t c = 0; c < clips.size() && static_cast<int>(out.size()) < max_windows; ++c) {
      const int s = k * window;
      if (s + window > static_cast<int>(clips[c].frames)) continue;
      out.push_back({static_cast<int>(c), s});
      any = true;
    }
    if (!any) break;
  }
  return out;
}

}  // namespace t2s
