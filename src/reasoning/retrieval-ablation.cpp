#include "think2sing/reasoning/retrieval-ablation.h"

#include <fmt/format.h>

#include "think2sing/core/error.h"
#include "think2sing/dataset/dataset-index.h"

namespace t2s {

namespace fs = std::filesystem;

SingCotInput clip_query(const ClipRecord& rec, const DescriptorThresholds& thresholds) {
  SingCotInput in;
  in.duration = rec.duration;
  std::vector<AcousticDescriptors> d;
  for (const auto& l : rec.lines) d.push_back(l.descriptors);
  discretise(d, thresholds);
  for (std::size_t i = 0; i < rec.lines.size(); ++i) {
    AnalyzedLine a;
    a.start = rec.lines[i].start;
    a.end = rec.lines[i].end;
    a.text = rec.lines[i].text;
    a.syllables = rec.lines[i].syllables;
    a.descriptors = d[i];
    in.lines.push_back(a);
  }
  return in;
}

double AblationRow::mean_f1() const {
  double m = 0.0;
  for (const auto& c : counts) m += c.f1() / static_cast<double>(counts.size());
  return m;
}

namespace {

struct Query {
  SingCotInput input;
  std::vector<MotionSubtitle> truth;
  std::string song;
};

std::vector<Query> split_queries(const fs::path& data_dir, const std::string& split, const AgraIndex& index) {
  std::vector<Query> out;
  for (const auto& name : dataset_clips(data_dir, split)) {
    const ClipRecord rec = read_clip_record(data_dir / "clips" / name / "record.json");
    out.push_back({clip_query(rec, index.thresholds()), rec.subtitles, rec.song_id});
  }
  if (out.empty()) throw InputError(data_dir.string(), fmt::format("the dataset has no clip in split '{}'", split));
  return out;
}

AblationRow score(const std::vector<Query>& queries, const AgraIndex& index, SingCotOptions options, bool leave_song_out,
                  std::string name) {
  AblationRow row;
  row.name = std::move(name);
  for (const auto& q : queries) {
    options.exclude_song = leave_song_out ? q.song : std::string();
    auto backend = make_offline_reasoner();
    const SingCotResult r = run_sing_cot(q.input, &index, *backend, options);
    const auto c = match_events(r.subtitles, q.truth);
    for (std::size_t k = 0; k < c.size(); ++k) row.counts[k] += c[k];
    for (int k = 1; k <= 3; ++k) row.passed_by[static_cast<std::size_t>(k)] += r.passed_round > 0 && r.passed_round <= k;
    ++row.songs;
  }
  return row;
}

}  // namespace

std::vector<AblationRow> run_retrieval_ablation(const fs::path& data_dir, const AgraIndex& index, const std::vector<RetrievalMode>& modes,
                                                const AblationOptions& options, const Progress& progress) {
  const auto queries = split_queries(data_dir, options.split, index);
  std::vector<AblationRow> rows;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    SingCotOptions o = options.sing_cot;
    o.retrieval = modes[m];
    rows.push_back(score(queries, index, o, options.leave_song_out, std::string(retrieval_mode_name(modes[m]))));
    progress(static_cast<std::int64_t>(m + 1), static_cast<std::int64_t>(modes.size()));
  }
  return rows;
}

std::string ablation_markdown(const std::vector<AblationRow>& rows) {
  std::string md = "| retrieval | eyebrows | eyes | mouth | neck | mean | pass@1 | pass@2 | pass@3 |\n"
                   "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows) {
    md += "| " + r.name + " |";
    for (const auto& c : r.counts) md += fmt::format(" {:.3f} |", c.f1());
    const double n = std::max(1, r.songs);
    md += fmt::format(" {:.3f} | {:.2f} % | {:.2f} % | {:.2f} % |\n", r.mean_f1(), 100.0 * r.passed_by[1] / n,
                      100.0 * r.passed_by[2] / n, 100.0 * r.passed_by[3] / n);
  }
  return md;
}

double WeightFit::mean(const std::array<double, 4>& f1) {
  double m = 0.0;
  for (double f : f1) m += f / static_cast<double>(f1.size());
  return m;
}

nlohmann::json WeightFit::report() const {
  auto regions = [](const std::array<double, 4>& f1) {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t r = 0; r < f1.size(); ++r) j[std::string(region_name(kAllRegions[r]))] = f1[r];
    j["mean"] = mean(f1);
    return j;
  };
  return {{"protocol", "leave-one-song-out on the training split, offline Sing-CoT, event F1 (IoU >= 0.3), per-region coordinate ascent"},
          {"clips", clips},
          {"settings", settings},
          {"weights", best.to_json()},
          {"f1_default_weights", regions(default_f1)},
          {"f1_fitted", regions(fitted_f1)},
          {"f1_lyrics_only", regions(lyrics_f1)},
          {"heldout", {{"protocol", "training songs the fit did not query, same protocol"},
                       {"clips", heldout_clips},
                       {"f1_fitted", regions(heldout_fitted_f1)},
                       {"f1_default_weights", regions(heldout_default_f1)},
                       {"f1_lyrics_only", regions(heldout_lyrics_f1)}}},
          {"steps", steps}};
}

namespace {

// A move must gain more than two matched events' worth of F1 in its region (2 * 2 / (predicted +
// truth)), and at least 0.002: smaller gains on a small training split are noise.
double min_gain(const EventCounts& c) { return std::max(0.002, c.predicted + c.truth > 0 ? 4.0 / (c.predicted + c.truth) : 0.0); }
constexpr std::array<const char*, 5> kTerms = {"volume", "pitch", "rate", "emotion", "duration"};
constexpr std::array<double, 6> kGrid = {0.0, 0.1, 0.25, 0.5, 1.0, 2.0};
constexpr std::array<double, 4> kScale = {0.0, 0.5, 2.0, 4.0};

double& term(AgraRegionWeights& w, std::size_t t) {
  switch (t) {
    case 0: return w.volume;
    case 1: return w.pitch;
    case 2: return w.rate;
    case 3: return w.emotion;
    default: return w.duration;
  }
}

std::array<double, 4> region_f1(const std::array<EventCounts, 4>& counts) {
  std::array<double, 4> f{};
  for (std::size_t r = 0; r < f.size(); ++r) f[r] = counts[r].f1();
  return f;
}

}  // namespace

WeightFit fit_agra_weights(const fs::path& data_dir, const AgraIndex& index, const SingCotOptions& sing_cot, const Progress& progress) {
  // The fit's queries and the held-out songs that check it. A split larger than the fit's cap
  // already leaves songs out: the fit takes kMaxFitQueries spread over it, the check up to
  // kMaxHeldOutQueries of the rest. A smaller one gives every fourth song to the check.
  std::vector<Query> all = split_queries(data_dir, "train", index), queries, heldout;
  std::vector<bool> fits(all.size(), false);
  if (all.size() >= kMaxFitQueries + kMinHeldOutQueries) {
    for (std::size_t k = 0; k < kMaxFitQueries; ++k) fits[k * all.size() / kMaxFitQueries] = true;
  } else {
    for (std::size_t k = 0; k < all.size(); ++k) fits[k] = k % 4 != 3 || all.size() < 4;
  }
  std::vector<Query> rest;
  for (std::size_t k = 0; k < all.size(); ++k) (fits[k] ? queries : rest).push_back(std::move(all[k]));
  for (std::size_t k = 0; k < std::min(rest.size(), kMaxHeldOutQueries); ++k)
    heldout.push_back(std::move(rest[k * rest.size() / std::min(rest.size(), kMaxHeldOutQueries)]));
  constexpr int kSweeps = 2;
  const auto total = static_cast<std::int64_t>(2 + kSweeps * (kTerms.size() * (kGrid.size() + 1) + kScale.size() + 1) + 3);
  WeightFit fit;
  fit.clips = static_cast<int>(queries.size());
  fit.steps = nlohmann::json::array();
  auto run = [&](const AgraWeights& w) {
    SingCotOptions o = sing_cot;
    o.retrieval = RetrievalMode::kAgra;
    o.weights = w;
    const auto counts = score(queries, index, o, true, "agra").counts;
    ++fit.settings;
    progress(fit.settings, total);
    return counts;
  };
  {
    SingCotOptions o = sing_cot;
    o.retrieval = RetrievalMode::kLyrics;
    fit.lyrics_f1 = region_f1(score(queries, index, o, true, "lyrics").counts);
    progress(++fit.settings, total);
  }
  AgraWeights w;  // the defaults
  std::array<EventCounts, 4> current = run(w);
  fit.default_f1 = region_f1(current);
  // One coordinate move: every region tries `trial(region weights, grid value)`; a region takes the
  // value that beats its F1 by more than the noise guard.
  auto sweep_term = [&](const char* name, auto&& trial, const auto& grid, int sweep) {
    std::array<AgraRegionWeights, 4> best_w = w.regions;
    std::array<double, 4> best_f1 = region_f1(current);
    for (double v : grid) {
      AgraWeights t = w;
      for (auto& rw : t.regions) rw = trial(rw, v);
      if (t == w) continue;
      const auto f = region_f1(run(t));
      for (std::size_t r = 0; r < 4; ++r)
        if (f[r] > best_f1[r] + min_gain(current[r])) best_f1[r] = f[r], best_w[r] = t.regions[r];
    }
    bool moved = false;
    for (std::size_t r = 0; r < 4; ++r) {
      if (best_w[r] == w.regions[r]) continue;
      fit.steps.push_back({{"region", region_name(kAllRegions[r])}, {"term", name}, {"f1", best_f1[r]}, {"sweep", sweep}});
      w.regions[r] = best_w[r];
      moved = true;
    }
    if (moved) current = run(w);  // regions interact slightly through validation feedback
  };
  for (int sweep = 1; sweep <= kSweeps; ++sweep) {
    for (std::size_t t = 0; t < kTerms.size(); ++t)
      sweep_term(kTerms[t], [t](AgraRegionWeights rw, double v) { return term(rw, t) = v, rw; }, kGrid, sweep);
    // All of a region's terms scaled at once (reaches, e.g., lyrics only: scale 0).
    sweep_term("scale", [](AgraRegionWeights rw, double v) {
      for (std::size_t t = 0; t < kTerms.size(); ++t) term(rw, t) *= v;
      return rw;
    }, kScale, sweep);
  }
  fit.best = w;
  fit.fitted_f1 = region_f1(current);
  // The check: the same protocol on songs the fit never saw.
  fit.heldout_clips = static_cast<int>(heldout.size());
  if (!heldout.empty()) {
    SingCotOptions o = sing_cot;
    o.retrieval = RetrievalMode::kAgra;
    o.weights = w;
    fit.heldout_fitted_f1 = region_f1(score(heldout, index, o, true, "agra").counts);
    o.weights = AgraWeights{};
    fit.heldout_default_f1 = region_f1(score(heldout, index, o, true, "agra").counts);
    o.retrieval = RetrievalMode::kLyrics;
    o.weights.reset();
    fit.heldout_lyrics_f1 = region_f1(score(heldout, index, o, true, "lyrics").counts);
  }
  progress(total, total);
  return fit;
}

}  // namespace t2s
