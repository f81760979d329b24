#pragma once
// One processed clip of a dataset (data/clips/<name>/record.json): everything the index,
// training, retrieval and the statistics need, next to the clip's feature files:
//   features.t2sf   frame features (audio/frame-features.h)
//   intensity.npz   landmark amplitudes dL [T, 42] (metres) of the motion-intensity proxy + fps
//   motion.npz      the ground-truth motion
//   subtitles.srt   the annotated motion subtitles
//   analysis.json   the full analysis
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct LineRecord {
  double start = 0.0, end = 0.0;
  std::string text;
  std::string emotion;  // from the corpus' meta.json; empty when unknown
  int syllables = 0;
  AcousticDescriptors descriptors;  // raw values; levels set when the index is built
};

// Mean landmark displacement from neutral per region (mm), global/neck pose zeroed.
inline constexpr std::array<const char*, 4> kDisplacementRegions = {"eyebrows", "eyes", "nose", "mouth"};

struct ClipRecord {
  int format_version = 1;
  std::string name;
  std::string song_id;
  std::string singer_id;
  std::string split;       // the corpus' own split ("train"/"test", meta.json; e.g. a lyric-disjoint synth) or empty
  std::string source_dir;  // the corpus clip folder (absolute)
  // What the model's features (features.t2sf) were made from: "vocal" (the clip's voice file), "mix"
  // (its mix.wav) or "separated" (the mix's vocal estimate); empty in datasets built before it was
  // recorded. `eval` analyses the clip the same way (pipeline/song-inputs.h).
  std::string features_from;
  std::string head_model;
  double duration = 0.0;
  double fps = 30.0;
  std::size_t frames = 0;
  double silence_rate = 0.0;
  double tempo_bpm = 0.0;
  std::vector<double> beats;  // from the mix
  std::vector<LineRecord> lines;
  std::vector<MotionSubtitle> subtitles;
  std::array<double, 4> displacement_mm{};
  std::vector<std::string> skipped;  // steps that could not run, with the reason
  int annotator_version = 1;  // the rules its subtitles were made with (kAnnotatorVersion; absent = 1)
};

nlohmann::json clip_record_json(const ClipRecord& record);
ClipRecord clip_record_from_json(const nlohmann::json& j, const std::string& source);
ClipRecord read_clip_record(const std::filesystem::path& path);

}  // namespace t2s
