#pragma once
// data/index.sqlite: clips, lines (with raw descriptors and per-singer levels), annotated
// subtitles, acoustic thresholds (per singer and the global ones for unseen singers) and the
// song-disjoint split. Always derived from the clip records, so it can be rebuilt at any time.
//
// Schema (docs/FORMATS.md):
//   meta(key, value)                         format_version, split_seed, split_rule
//   clips(id, name, song_id, singer_id, split, duration, fps, frames, head_model, silence_rate,
//         tempo_bpm, source_dir)
//   lines(id, clip_id, idx, start, end, text, emotion, syllables, volume_dbfs, pitch_hz, rate,
//         volume_level, pitch_level, rate_level)
//   subtitles(id, clip_id, region, start, end, description)
//   thresholds(scope, descriptor, p25, p75)  scope = 'global' (train lines) or a singer id
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "think2sing/dataset/clip-record.h"

namespace t2s {

inline constexpr int kDatasetIndexVersion = 1;

// The song-disjoint 9:1 split: songs sorted, shuffled with `seed`, the first ceil(10 %) to test
// (none when there is only one song). Returns song_id -> "train" | "test".
std::map<std::string, std::string> split_songs(const std::vector<std::string>& song_ids, std::uint64_t seed);

// Writes index.sqlite (atomically: a temp file renamed) and thresholds.json into `data_dir` from
// `records`. Sets every line's levels from its singer's percentiles.
void write_dataset_index(const std::filesystem::path& data_dir, std::vector<ClipRecord> records, std::uint64_t split_seed);

// Reads every clip record under data_dir/clips (sorted by name).
std::vector<ClipRecord> read_clip_records(const std::filesystem::path& data_dir);

// The clips of a split ("train", "test", or "all" for every clip) as listed in the index: names in order.
std::vector<std::string> dataset_clips(const std::filesystem::path& data_dir, const std::string& split);

}  // namespace t2s
