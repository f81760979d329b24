#pragma once
// AGRA, acoustic-guided retrieval augmentation (paper §AGRA): an index over the annotated lines of
// a dataset's training split, queried per sung line by the multimodal unit sub_s = (lyric,
// volume/pitch/rate levels) and, once Sing-CoT step 1 has run, the line's emotion.
//
// The index file (default DATA/agra.sqlite, schema in docs/FORMATS.md) holds every training line,
// its region subtitles relative to the line start, an FTS5 table over the lyrics and the dataset's
// global acoustic thresholds (for discretising an unseen song).
//
// Score of a candidate line c for a query q, per region r (documented in docs/FORMATS.md):
//   agra:   S_r = bm25(q, c) / max_c' bm25(q, c') + sum over d in volume, pitch, rate of w_r,d [level_d(q) = level_d(c)]
//                 + w_r,emotion [emotion(q) known and = emotion(c)] + w_r,duration * max(0, 1 - |ln(d_q / d_c)| / ln 2)
//   lyrics: S_r = normalised bm25 only (lines without a shared word are not candidates)
//   none:   no exemplars
// (bm25 here is SQLite's -bm25(), larger = better.) Ties go to the lower line id. The weights are
// AgraWeights{} (untuned) or those `think2sing index tune` fitted and stored in the index.
//
// Not thread-safe per object (one SQLite connection); open one AgraIndex per thread.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/lyrics/emotion.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

class Database;

enum class RetrievalMode { kAgra, kLyrics, kNone };
std::string_view retrieval_mode_name(RetrievalMode mode);          // "agra", "lyrics", "none"
std::optional<RetrievalMode> parse_retrieval_mode(std::string_view name);

inline constexpr int kAgraIndexVersion = 1;

// Builds DATA/agra.sqlite (or `output`) from DATA/index.sqlite and DATA/thresholds.json, using the
// lines of clips in the `train` split. Written atomically. Throws InputError when the dataset is
// missing or unreadable. Returns the number of indexed lines.
std::size_t build_agra_index(const std::filesystem::path& data_dir, const std::filesystem::path& output = {});

// A region event of an exemplar, relative to its line: seconds after the line start.
struct RelativeEvent {
  Region region = Region::kMouth;
  double start = 0.0;
  double end = 0.0;
  std::string description;
};

// Linear time warp of events from a line of `source_duration` seconds onto [target_start,
// target_end]: t -> target_start + t * (target_end - target_start) / source_duration.
std::vector<MotionSubtitle> warp_events(const std::vector<RelativeEvent>& events, double source_duration,
                                        double target_start, double target_end);

struct AgraQuery {
  double start = 0.0, end = 0.0;  // seconds, of the query line
  std::string text;
  std::optional<Level> volume, pitch, rate;
  std::optional<Emotion> emotion;  // from Sing-CoT step 1; nullopt = unknown
  std::string exclude_song;        // cross-validation: lines of this song are not candidates ("" = none)
};

// The acoustic, emotion and duration terms of the agra score of one region, relative to the
// normalised BM25 in [0, 1]. The defaults are the untuned score (w_level = 0.5 split evenly over the
// three levels, w_emotion = 0.25, no duration term); `think2sing index tune` fits them per region.
struct AgraRegionWeights {
  double volume = 0.5 / 3, pitch = 0.5 / 3, rate = 0.5 / 3;  // per agreeing level
  double emotion = 0.25;                                      // emotion(q) = emotion(c)
  double duration = 0.0;                                      // x max(0, 1 - |ln(d_q / d_c)| / ln 2)
  bool operator==(const AgraRegionWeights&) const = default;
};

struct AgraWeights {
  std::array<AgraRegionWeights, 4> regions{};  // kAllRegions order
  bool operator==(const AgraWeights&) const = default;
  // Every region: w_level / 3 per agreeing level, w_emotion, no duration term.
  static AgraWeights uniform(double level, double emotion);
  nlohmann::json to_json() const;
  static AgraWeights from_json(const nlohmann::json& j);  // throws nlohmann::json::exception
};

struct Exemplar {
  std::int64_t line_id = 0;
  std::string clip;
  std::string text;
  std::optional<Emotion> emotion;
  std::optional<Level> volume, pitch, rate;
  double duration = 0.0;     // of the exemplar line, seconds
  double bm25 = 0.0;         // normalised to [0, 1] over the candidates of this query
  int level_agreement = 0;   // 0..3
  bool emotion_match = false;
  double duration_similarity = 0.0;  // max(0, 1 - |ln(d_q / d_c)| / ln 2)
  std::array<double, 4> region_score{};  // S per region (kAllRegions order); lyrics mode: bm25'
  double score = 0.0;                    // mean of region_score: the list's order
  std::vector<RelativeEvent> relative;  // as stored
  std::vector<MotionSubtitle> events;   // re-timed onto the query line
};

class AgraIndex {
 public:
  // Opens an index file, or DIR/agra.sqlite for a directory. Throws InputError when missing or
  // not an AGRA index.
  explicit AgraIndex(const std::filesystem::path& path);
  ~AgraIndex();
  AgraIndex(const AgraIndex&) = delete;
  AgraIndex& operator=(const AgraIndex&) = delete;

  // The exemplars for `query`, best first by the mean region score: the union of the top `k` of
  // every region (so between k and 4k), scored with `weights` (default: the index's own).
  std::vector<Exemplar> query(const AgraQuery& query, RetrievalMode mode, int k) const { return this->query(query, mode, k, weights_); }
  std::vector<Exemplar> query(const AgraQuery& query, RetrievalMode mode, int k, const AgraWeights& weights) const;

  const DescriptorThresholds& thresholds() const { return thresholds_; }
  // The agra weights stored in the index by `think2sing index tune` (AgraWeights{} when never tuned).
  const AgraWeights& weights() const { return weights_; }
  bool tuned() const { return tuned_; }
  std::size_t size() const { return lines_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Line {
    std::int64_t id = 0;
    std::string clip, song, text;
    std::optional<Emotion> emotion;
    std::optional<Level> volume, pitch, rate;
    double duration = 0.0;
    std::vector<RelativeEvent> events;
  };
  std::filesystem::path path_;
  std::unique_ptr<Database> db_;
  std::vector<Line> lines_;  // sorted by id
  DescriptorThresholds thresholds_;
  AgraWeights weights_;
  bool tuned_ = false;
};

// Stores `weights` (and `report`, the tuning's evidence) in the index file at `path`, replacing
// earlier ones. Throws InputError when the file is not an AGRA index.
void store_agra_weights(const std::filesystem::path& path, const AgraWeights& weights, const nlohmann::json& report);

// FTS5 MATCH expression for a lyric: its lowercase word tokens, quoted, joined with OR
// ("" when the text has no word).
std::string fts_query(std::string_view text);

}  // namespace t2s
