// think2sing synth: the Festival-sung synthetic corpus with ground-truth motion.
#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/synth/corpus.h"

namespace t2s::cli {
namespace {
struct SynthOptions {
  int songs = 12;
  int singers = 8;
  std::uint64_t seed = 0;
  bool lyric_disjoint = true;  // the default since issue 39: no evaluation a user runs is inflated by shared lines
  std::string lines = "14-20";
  std::string output;
};

void run_synth(const SynthOptions& o) {
  CorpusOptions c;
  c.songs = o.songs;
  c.singers = o.singers;
  c.seed = o.seed;
  c.lyric_disjoint = o.lyric_disjoint;
  const auto dash = o.lines.find('-');
  try {
    c.min_lines = std::stoi(o.lines.substr(0, dash));
    c.max_lines = dash == std::string::npos ? c.min_lines : std::stoi(o.lines.substr(dash + 1));
  } catch (const std::exception&) {
    throw UserError("--lines-per-song: '" + o.lines + "' is not MIN-MAX (e.g. 14-20)");
  }
  c.output = o.output;
  c.threads = worker_threads();
  ProgressBar bar("synth", "songs");
  auto summary = synthesize_corpus(c, bar.progress());
  bar.finish();
  log_info("corpus {}: {} clips written, {} already present, {:.1f} min of new audio", o.output, summary.written,
           summary.skipped, summary.seconds_of_audio / 60.0);
}
}  // namespace

void add_synth_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<SynthOptions>();
  auto* cmd = root.add_subcommand("synth", "Generate a synthetic sung corpus: scores, Festival vocals, mixes, performer motion");
  cmd->add_option("--songs", o->songs, "Number of songs")->check(CLI::Range(1, 100000));
  cmd->add_option("--singers", o->singers, "Number of distinct synthetic singers")->check(CLI::Range(1, 1000));
  add_seed_option(cmd, &o->seed);
  cmd->add_flag("--lyric-disjoint,!--lyric-overlap", o->lyric_disjoint,
                "Test songs (every 10th by seed, at least one of two or more) sing only held-out lyric lines that no "
                "training song sings; meta.json records the split and `dataset build` keeps it (the default; "
                "--lyric-overlap: every song draws from the whole bank and `dataset build` splits by song)");
  cmd->add_option("--lines-per-song", o->lines, "Lines per song, MIN-MAX (shorter songs for quick experiments)")->capture_default_str();
  add_output_option(cmd, &o->output, "corpus directory");
  registry.add(cmd, [o] { run_synth(*o); });
}

}  // namespace t2s::cli
