// think2sing index: the AGRA retrieval index (SQLite FTS5 + acoustic levels): build it, fit its
// score weights on the training split, and report the retrieval ablation on a split.
#include <fmt/format.h>

#include <set>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/reasoning/retrieval-ablation.h"
#include "think2sing/retrieval/agra-index.h"

namespace t2s::cli {
namespace {
struct IndexOptions {
  std::string data;
  std::string index;
  std::string output;
  std::string split = "test";
  bool tune = true;
  bool leave_song_out = false;
  std::vector<std::string> retrieval = {"agra", "lyrics", "none"};
  int top_k = 5;
};

std::filesystem::path index_path(const IndexOptions& o) {
  return o.index.empty() ? std::filesystem::path(o.data) / "agra.sqlite" : std::filesystem::path(o.index);
}

// `required`: an explicit `index tune` (a user error when there is nothing to fit) rather than the
// fit that `index build` runs by default (skipped with a warning then).
void tune(const IndexOptions& o, const std::filesystem::path& path, bool required) {
  std::set<std::string> songs;
  for (const auto& name : dataset_clips(o.data, "train"))
    songs.insert(read_clip_record(std::filesystem::path(o.data) / "clips" / name / "record.json").song_id);
  if (songs.size() < 2) {
    const std::string why = fmt::format("the training split has {} song(s); leave-one-song-out needs at least 2", songs.size());
    if (required) throw UserError("index tune: " + why);
    log_warn("not fitting the AGRA weights ({}): the index keeps the untuned ones", why);
    return;
  }
  AgraIndex index(path);
  SingCotOptions sing_cot;
  sing_cot.top_k = o.top_k;
  ProgressBar bar("index tune", "settings");
  const WeightFit fit = fit_agra_weights(o.data, index, sing_cot, bar.progress());
  bar.finish();
  store_agra_weights(path, fit.best, fit.report());
  log_info("AGRA weights fitted by leave-one-song-out over {} training clips ({} settings): mean event F1 {:.3f} "
           "(untuned {:.3f}, lyrics-only {:.3f})",
           fit.clips, fit.settings, WeightFit::mean(fit.fitted_f1), WeightFit::mean(fit.default_f1), WeightFit::mean(fit.lyrics_f1));
}
}  // namespace

void add_index_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<IndexOptions>();
  auto* cmd = root.add_subcommand("index", "AGRA retrieval index over annotated lines");
  cmd->require_subcommand(1);

  auto* build = cmd->add_subcommand("build", "Build the retrieval index from a dataset (and fit its score weights)");
  build->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_output_option(build, &o->output, "index file (default: DATA/agra.sqlite)", false);
  build->add_flag("!--no-tune", o->tune, "Skip fitting the level/emotion weights (leave-one-song-out on the training split)");
  registry.add(build, [o] {
    const std::filesystem::path target = o->output.empty() ? std::filesystem::path(o->data) / "agra.sqlite" : std::filesystem::path(o->output);
    const std::size_t lines = build_agra_index(o->data, target);
    log_info("AGRA index: {} training lines -> {}", lines, target.string());
    if (o->tune) tune(*o, target, false);
    fmt::print("{}\n", target.string());
  });

  auto* tune_cmd = cmd->add_subcommand("tune", "Fit the level/emotion weights of DATA/agra.sqlite (or --index) by leave-one-song-out on the training split");
  tune_cmd->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_index_option(tune_cmd, &o->index);
  registry.add(tune_cmd, [o] { tune(*o, index_path(*o), true); });

  auto* eval = cmd->add_subcommand("eval", "Retrieval ablation on DATA/agra.sqlite (or --index): offline Sing-CoT vs the annotated subtitles of a split (event F1, pass@k)");
  eval->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  add_index_option(eval, &o->index);
  eval->add_option("--split", o->split, "Dataset split whose clips are the queries: test, train, all (train + test: for an index of another corpus)");
  eval->add_flag("--leave-song-out", o->leave_song_out, "Never retrieve lines of the query's own song (cross-validation on the index's own corpus)");
  eval->add_option("--retrieval", o->retrieval, "Rows: agra, lyrics, none")
      ->check(CLI::IsMember({"agra", "lyrics", "none"}))
      ->delimiter(',');
  eval->add_option("--top-k", o->top_k, "Exemplars retrieved per line")->check(CLI::Range(1, 100));
  add_output_option(eval, &o->output, "Markdown table (default: stdout only)", false);
  registry.add(eval, [o] {
    AgraIndex index(index_path(*o));
    std::vector<RetrievalMode> modes;
    for (const auto& r : o->retrieval) modes.push_back(*parse_retrieval_mode(r));
    AblationOptions options;
    options.split = o->split;
    options.leave_song_out = o->leave_song_out;
    options.sing_cot.top_k = o->top_k;
    ProgressBar bar("index eval", "rows");
    const auto rows = run_retrieval_ablation(o->data, index, modes, options, bar.progress());
    bar.finish();
    const std::string md = fmt::format(
        "Offline Sing-CoT vs annotated subtitles, {} {} songs (event F1, IoU >= 0.3; AGRA weights {}):\n\n{}",
        rows.empty() ? 0 : rows.front().songs, o->split, index.tuned() ? "fitted by `index tune`" : "untuned defaults",
        ablation_markdown(rows));
    if (!o->output.empty()) write_file_atomic(o->output, md);
    fmt::print("{}", md);
  });
}

}  // namespace t2s::cli
