#pragma once
// The paper's retrieval ablation (AGRA vs lyrics-only RAG vs no retrieval) on a dataset split, and
// the fitting of AGRA's score weights on the training split by leave-one-song-out cross-validation.
//
// Every clip of the split is a query: its measured lines, discretised with the index's global
// thresholds (as an unseen singer's), run through offline Sing-CoT; the subtitles are scored
// against the clip's annotated ones by per-region event F1 (reasoning/subtitle-match.h).
// Not thread-safe (one AgraIndex).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/core/progress.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/reasoning/subtitle-match.h"

namespace t2s {

// A dataset clip's lines as Sing-CoT's query: the dataset build's measured lines, their levels
// discretised with `thresholds` (an index's global ones: as for an unseen singer).
SingCotInput clip_query(const ClipRecord& record, const DescriptorThresholds& thresholds);

struct AblationRow {
  std::string name;                     // "agra", "lyrics", "none" (or a weight setting when tuning)
  std::array<EventCounts, 4> counts{};  // per region, kAllRegions order
  std::array<int, 4> passed_by{};       // [k] = songs whose validation passed within k rounds (k = 1..3)
  int songs = 0;
  double mean_f1() const;  // mean over the four regions of the per-region F1
};

struct AblationOptions {
  std::string split = "test";   // or "all": train + test (for an index of another corpus)
  SingCotOptions sing_cot;       // .retrieval is set per row
  bool leave_song_out = false;   // exclude each query's own song from retrieval (cross-validation)
};

// One row per mode, over the clips of `options.split` in `data_dir`. Progress: clips x modes.
std::vector<AblationRow> run_retrieval_ablation(const std::filesystem::path& data_dir, const AgraIndex& index,
                                                const std::vector<RetrievalMode>& modes, const AblationOptions& options,
                                                const Progress& progress = {});

// | retrieval | eyebrows | eyes | mouth | neck | mean | pass@1 | pass@2 | pass@3 | (the paper's layout)
std::string ablation_markdown(const std::vector<AblationRow>& rows);

struct WeightFit {
  AgraWeights best;
  std::array<double, 4> default_f1{}, fitted_f1{}, lyrics_f1{};  // per region, the same protocol
  int clips = 0;          // the fit's queries
  int settings = 0;       // weight settings scored
  // The check on training songs the fit did not query (report()["heldout"]): the fit's F1 above is
  // measured on the queries it maximised, these are not.
  int heldout_clips = 0;
  std::array<double, 4> heldout_fitted_f1{}, heldout_default_f1{}, heldout_lyrics_f1{};
  nlohmann::json steps;   // the accepted coordinate moves: [{"region", "term", "f1", "sweep"}]
  static double mean(const std::array<double, 4>& f1);
  nlohmann::json report() const;
};

// Fits AGRA's per-region weights on the training split by coordinate ascent: every training clip
// queries the index without its own song's lines (leave-one-song-out); each term (volume, pitch,
// rate, emotion, duration, then all of them scaled together) is swept over a grid for all regions
// at once, and a region moves to a value only when its event F1 rises by more than two matched
// events' worth (noise guard). Two sweeps from the defaults. Progress: settings scored.
// At most kMaxFitQueries training clips query (evenly spread over the split, in order), so the fit
// grows with the index, not with its square: each query searches every line of the index. Songs
// the fit does not query (the rest of a large split, every fourth song of one with fewer than
// kMaxFitQueries + kMinHeldOutQueries) check it: up to kMaxHeldOutQueries of them score the fitted,
// untuned and lyrics-only settings.
inline constexpr std::size_t kMaxFitQueries = 80;
inline constexpr std::size_t kMinHeldOutQueries = 20;
inline constexpr std::size_t kMaxHeldOutQueries = 40;
WeightFit fit_agra_weights(const std::filesystem::path& data_dir, const AgraIndex& index, const SingCotOptions& sing_cot,
                           const Progress& progress = {});

}  // namespace t2s
