#pragma once
// `think2sing dataset build|merge`: corpus clips -> a dataset (data/clips/<name>/ + index.sqlite).
//
// A corpus clip folder holds an audio file (vocal.wav, else mix.wav, else audio.*), motion.npz,
// optionally lyrics (lyrics.lrc / .srt / .txt), mix.wav (beats) and meta.json (song_id,
// singer_id, per-line emotions). For each clip: analysis (timed lines, descriptors, beats,
// silence rate, frame features), annotation (motion subtitles), motion-intensity amplitudes and
// displacement statistics. Incremental and resumable: a finished clip (record.json present) is
// skipped; a clip is written under a temporary name and renamed, so a failure or a kill never
// leaves it half-written; a clip that fails is reported and skipped.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "think2sing/core/progress.h"

namespace t2s {

struct DatasetBuildOptions {
  std::filesystem::path corpus;
  std::filesystem::path output;
  int shard_index = 0;  // process clips whose sorted position % shard_count == shard_index
  int shard_count = 1;
  std::string head;     // head model for motions whose own head is not built in ("flame:PATH")
  std::uint64_t split_seed = 0;
  int threads = 1;
  // Where the model's frame features (features.t2sf) come from when a clip has both stems:
  // "vocal" (the clean vocal, as the lines and their descriptors always are), "mix" (what a
  // user's recording sounds like: the voice over the band) or "separated" (the vocal estimate of
  // the mix, or of the voice alone when a clip has no mix: what `--separate-vocals` hears).
  std::string features_from = "vocal";
};

struct DatasetBuildSummary {
  int processed = 0;
  int skipped = 0;   // already done
  std::vector<std::string> failed;  // "clip: error message"
  int total_clips = 0;  // in the index afterwards
};

// A corpus clip's voice (the first of vocal.wav, vocal.flac, mix.wav, audio.wav/.flac/.mp3/.ogg)
// and lyrics (lyrics.lrc, .srt, .txt) as `dataset build` reads them; empty when it has none.
std::filesystem::path clip_audio_file(const std::filesystem::path& clip);
std::filesystem::path clip_lyrics_file(const std::filesystem::path& clip);

// Parses "--shard i/n" ("0/4"); throws UserError when malformed.
void parse_shard(const std::string& text, int* index, int* count);

DatasetBuildSummary build_dataset(const DatasetBuildOptions& options, const Progress& progress = {});

// Copies the clip folders of several shard datasets into `output` and builds one index.
DatasetBuildSummary merge_datasets(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& output,
                                   std::uint64_t split_seed);

}  // namespace t2s
