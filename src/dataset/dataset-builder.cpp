#include "think2sing/dataset/dataset-builder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include <nlohmann/json.hpp>

#include "think2sing/annotate/annotator.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/core/parallel.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/head/head-model.h"
#include "think2sing/intensity/motion-intensity.h"
#include "think2sing/io/npz.h"
#include "think2sing/io/text-file.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {
namespace fs = std::filesystem;
namespace {

fs::path first_existing(const fs::path& dir, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (fs::exists(dir / n)) return dir / n;
  return {};
}

std::vector<fs::path> list_clips(const fs::path& corpus) {
  std::vector<fs::path> clips;
  if (!fs::is_directory(corpus)) throw InputError(corpus.string(), "not a directory");
  for (const auto& e : fs::directory_iterator(corpus)) {
    const auto name = e.path().filename().string();
    if (e.is_directory() && !name.empty() && name[0] != '.' && fs::exists(e.path() / "motion.npz")) clips.push_back(e.path());
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

// Per-region mean landmark displacement from neutral (mm), the 42 intensity amplitudes and the 84
// signed displacements of the intensity proxy.
void landmark_statistics(const HeadModel& head, const MotionSequence& motion, ClipRecord* record, std::vector<float>* amplitudes,
                         std::vector<float>* displacement) {
  auto lm = head.sequence_landmarks(motion, {.zero_global = true, .zero_neck = true});
  std::vector<float> neutral(kNumLandmarks * 3);
  head.landmarks68(head.template_vertices().data(), neutral.data());
  const std::size_t n = motion.frames();
  const std::pair<int, int> ranges[4] = {{landmarks::kBrowsBegin, landmarks::kBrowsEnd},
                                         {landmarks::kEyesBegin, landmarks::kEyesEnd},
                                         {landmarks::kNoseBegin, landmarks::kNoseEnd},
                                         {landmarks::kMouthBegin, landmarks::kMouthEnd}};
  for (int r = 0; r < 4; ++r) {
    double sum = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      for (int l = ranges[r].first; l < ranges[r].second; ++l) {
        const float* p = &lm[(t * kNumLandmarks + l) * 3];
        const float* q = &neutral[l * 3];
        sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      }
    }
    record->displacement_mm[r] = n ? 1000.0 * sum / (n * (ranges[r].second - ranges[r].first)) : 0.0;
  }
  auto intensity = motion_intensity_from_landmarks(lm, n, neutral.data(), 0, n);
  *amplitudes = denormalise_intensity(intensity);
  *displacement = signed_displacement_from_landmarks(lm, n, neutral.data());
}

// The head the clip's motion is annotated on: the built-in one, or `head_spec` (e.g. a FLAME .npz)
// for another head; null when neither applies (then only the head pose is annotated).
std::shared_ptr<const HeadModel> annotation_head(const MotionSequence& motion, const std::string& head_spec, const fs::path& clip) {
  if (motion.head_model == "t2s-head-v1") return load_head_model("t2s-head-v1");
  if (head_spec.empty()) return nullptr;
  auto head = load_head_model(head_spec);
  if (head->num_expressions() != motion.num_expressions) {
    throw UserError(clip.string() + ": motion has " + std::to_string(motion.num_expressions) + " expression coefficients, head '" +
                    head_spec + "' has " + std::to_string(head->num_expressions()));
  }
  return head;
}

// Annotates the motion (a stable per-clip synonym seed: FNV-1a of the clip name) into r.subtitles and
// writes subtitles.srt and record.json (last: its presence marks the clip finished) into `out`.
void write_annotation(ClipRecord& r, const MotionSequence& motion, const HeadModel* head, const fs::path& out) {
  AnnotationOptions opts;
  opts.seed = 1469598103934665603ull;
  for (unsigned char c : r.name) opts.seed = (opts.seed ^ c) * 1099511628211ull;
  const Annotation annotation = head ? annotate_motion(*head, motion, opts) : annotate_head_pose(motion, opts);
  r.subtitles = annotation.subtitles();
  r.annotator_version = kAnnotatorVersion;
  write_file_atomic(out / "subtitles.srt", write_motion_subtitles(r.subtitles));
  write_file_atomic(out / "record.json", clip_record_json(r).dump(1) + "\n");
}

ClipRecord process_clip(const fs::path& clip, const fs::path& out, const std::string& head_spec, const std::string& features_from) {
  ClipRecord r;
  r.name = clip.filename().string();
  r.source_dir = fs::absolute(clip).lexically_normal().string();
  nlohmann::json meta;
  if (fs::exists(clip / "meta.json")) {
    try {
      meta = nlohmann::json::parse(read_text_file(clip / "meta.json"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError((clip / "meta.json").string(), std::string("not valid JSON: ") + e.what());
    }
  }
  r.song_id = meta.value("song_id", r.name);
  r.singer_id = meta.value("singer_id", std::string("unknown"));
  r.split = meta.value("split", std::string());
  if (!r.split.empty() && r.split != "train" && r.split != "test")
    throw InputError((clip / "meta.json").string(), "split must be \"train\" or \"test\", not \"" + r.split + "\"");

  // Analysis: descriptors on the vocal stem, beats on the mix.
  const fs::path audio = clip_audio_file(clip);
  if (audio.empty()) throw InputError(clip.string(), "no audio file (vocal.wav, mix.wav or audio.*)");
  AnalysisOptions ao;
  ao.lyrics = clip_lyrics_file(clip);
  const fs::path mix = clip / "mix.wav";
  if (fs::exists(mix) && audio != mix) ao.accompaniment = mix;
  Analysis analysis = analyze_audio(audio, ao);
  write_analysis(analysis, out);
  r.features_from = "vocal";
  if (features_from == "mix" && fs::exists(mix) && audio != mix) {
    r.features_from = "mix";
    // The model hears the mix; the lines, descriptors and subtitles stay the vocal's.
    AnalysisOptions mo;
    mo.fps = ao.fps;
    write_frame_features(out / "features.t2sf", analyze_audio(mix, mo).frames);
  } else if (features_from == "separated") {
    // The model hears the vocal estimate of the mix (of the voice alone when the song has no band), as
    // `animate --separate-vocals` gives it at inference.
    AnalysisOptions so;
    so.fps = ao.fps;
    so.separate_vocals = true;
    r.features_from = "separated";
    write_frame_features(out / "features.t2sf", analyze_audio(fs::exists(mix) ? mix : audio, so).frames);
  }
  r.duration = analysis.duration;
  r.silence_rate = analysis.silence_rate;
  r.tempo_bpm = analysis.beats.tempo_bpm;
  r.beats = analysis.beats.times;
  const auto meta_lines = meta.value("lines", nlohmann::json::array());
  for (std::size_t i = 0; i < analysis.lines.size(); ++i) {
    const auto& a = analysis.lines[i];
    LineRecord l;
    l.start = a.start;
    l.end = a.end;
    l.text = a.text;
    l.syllables = a.syllables;
    l.descriptors = a.descriptors;
    // The corpus' emotion of the line that overlaps this one most.
    double best = 0.0;
    for (const auto& m : meta_lines) {
      double ov = std::min(a.end, m.value("end", 0.0)) - std::max(a.start, m.value("start", 0.0));
      if (ov > best) {
        best = ov;
        l.emotion = m.value("emotion", std::string());
      }
    }
    r.lines.push_back(std::move(l));
  }

  // Motion: annotation with the motion's own head, intensity amplitudes, displacements.
  MotionSequence motion = read_motion(clip / "motion.npz");
  r.fps = motion.fps;
  r.frames = motion.frames();
  r.head_model = motion.head_model;
  const std::shared_ptr<const HeadModel> head = annotation_head(motion, head_spec, clip);
  if (head) {
    std::vector<float> amplitudes, displacement;
    landmark_statistics(*head, motion, &r, &amplitudes, &displacement);
    std::map<std::string, NpyArray> arrays;
    arrays["amplitude"] = npy_float32({motion.frames(), kNumIntensityLandmarks}, amplitudes);
    arrays["displacement"] = npy_float32({motion.frames(), kNumSignedIntensities}, displacement);
    arrays["fps"] = npy_float32_scalar(motion.fps);
    write_npz(out / "intensity.npz", arrays);
  } else {
    r.skipped.push_back("eyebrows/eyes/mouth annotation, motion intensity and displacements: motion uses head '" + motion.head_model +
                        "', which is not built in; pass --head flame:PATH to a FLAME .npz to annotate them");
  }
  fs::copy_file(clip / "motion.npz", out / "motion.npz", fs::copy_options::overwrite_existing);
  write_annotation(r, motion, head.get(), out);
  return r;
}

// A finished clip whose subtitles another generation of the annotation rules made: only its
// subtitles (and record) are made again; its analysis, features and intensities do not depend on them.
void reannotate_clip(ClipRecord r, const fs::path& clip, const fs::path& dir, const std::string& head_spec) {
  const MotionSequence motion = read_motion(dir / "motion.npz");
  const std::shared_ptr<const HeadModel> head = annotation_head(motion, head_spec, clip);
  write_annotation(r, motion, head.get(), dir);
}

}  // namespace

fs::path clip_audio_file(const fs::path& clip) {
  return first_existing(clip, {"vocal.wav", "vocal.flac", "mix.wav", "audio.wav", "audio.flac", "audio.mp3", "audio.ogg"});
}

fs::path clip_lyrics_file(const fs::path& clip) { return first_existing(clip, {"lyrics.lrc", "lyrics.srt", "lyrics.txt"}); }

void parse_shard(const std::string& text, int* index, int* count) {
  auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t a = 0, b = 0;
    *index = std::stoi(text.substr(0, slash), &a);
    *count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw UserError("--shard must look like i/n (e.g. 0/4), got '" + text + "'");
  }
  if (*count < 1 || *index < 0 || *index >= *count) throw UserError("--shard " + text + ": need 0 <= i < n");
}

DatasetBuildSummary build_dataset(const DatasetBuildOptions& o, const Progress& progress) {
  if (o.features_from != "vocal" && o.features_from != "mix" && o.features_from != "separated")
    throw UserError("dataset build: features come from \"vocal\", \"mix\" or \"separated\", not \"" + o.features_from + "\"");
  auto clips = list_clips(o.corpus);
  if (clips.empty()) throw InputError(o.corpus.string(), "holds no clip folders with a motion.npz");
  std::vector<fs::path> mine;
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (static_cast<int>(i % o.shard_count) == o.shard_index) mine.push_back(clips[i]);
  fs::create_directories(o.output / "clips");
  DatasetBuildSummary summary;
  std::mutex mutex;
  std::atomic<int> done{0};
  parallel_for(mine.size(), std::max(1, o.threads), [&](std::size_t i, int worker) {
    const auto& clip = mine[i];
    const auto name = clip.filename().string();
    const fs::path final_dir = o.output / "clips" / name;
    // a finished clip is kept; if another generation of the annotation rules made its subtitles,
    // those are made again (and it counts as processed)
    bool skip = fs::exists(final_dir / "record.json");
    const fs::path tmp = o.output / "clips" / ("." + name + ".tmp");
    try {
      if (skip) {
        ClipRecord done_record = read_clip_record(final_dir / "record.json");
        if (done_record.annotator_version != kAnnotatorVersion) {
          reannotate_clip(std::move(done_record), clip, final_dir, o.head);
          skip = false;
        }
      } else {
        fs::remove_all(tmp);
        fs::create_directories(tmp);
        process_clip(clip, tmp, o.head, o.features_from);
        fs::remove_all(final_dir);
        fs::rename(tmp, final_dir);
      }
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove_all(tmp, ec);
      std::lock_guard lock(mutex);
      summary.failed.push_back(name + ": " + e.what());
      log_warn("clip '{}' failed and is skipped: {}", name, e.what());
      return;
    }
    {
      std::lock_guard lock(mutex);
      (skip ? summary.skipped : summary.processed) += 1;
    }
    int d = ++done;
    if (worker == 0) progress(d, static_cast<std::int64_t>(mine.size()), name);
  });
  auto records = read_clip_records(o.output);
  summary.total_clips = static_cast<int>(records.size());
  write_dataset_index(o.output, std::move(records), o.split_seed);
  return summary;
}

DatasetBuildSummary merge_datasets(const std::vector<fs::path>& shards, const fs::path& output, std::uint64_t split_seed) {
  fs::create_directories(output / "clips");
  DatasetBuildSummary summary;
  for (const auto& shard : shards) {
    const auto clips = shard / "clips";
    if (!fs::is_directory(clips)) throw InputError(shard.string(), "not a dataset (no clips/ folder)");
    for (const auto& e : fs::directory_iterator(clips)) {
      const auto name = e.path().filename().string();
      if (!e.is_directory() || name[0] == '.' || !fs::exists(e.path() / "record.json")) continue;
      const auto target = output / "clips" / name;
      if (fs::exists(target / "record.json")) {
        ++summary.skipped;
        continue;
      }
      const auto tmp = output / "clips" / ("." + name + ".tmp");
      fs::remove_all(tmp);
      fs::copy(e.path(), tmp, fs::copy_options::recursive);
      fs::rename(tmp, target);
      ++summary.processed;
    }
  }
  auto records = read_clip_records(output);
  summary.total_clips = static_cast<int>(records.size());
  write_dataset_index(output, std::move(records), split_seed);
  return summary;
}

}  // namespace t2s
