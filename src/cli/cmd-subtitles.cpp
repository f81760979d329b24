// think2sing subtitles: AGRA retrieval + Sing-CoT reasoning -> validated motion subtitles.
#include "commands.h"
#include "options.h"

namespace t2s::cli {
namespace {
struct SubtitlesOptions {
  std::string audio;
  std::string lyrics;
  std::string index;
  std::string retrieval = "agra";
  int top_k = 5;
  LlmOptions llm;
  std::string output;
  std::string trace;
  std::uint64_t seed = 0;
};
}  // namespace

void add_subtitles_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<SubtitlesOptions>();
  auto* cmd = root.add_subcommand("subtitles", "Song (+ lyrics) -> motion subtitles by AGRA retrieval and Sing-CoT reasoning");
  add_audio_input(cmd, &o->audio);
  add_lyrics_option(cmd, &o->lyrics);
  add_index_option(cmd, &o->index);
  cmd->add_option("--retrieval", o->retrieval, "Retrieval: agra (lyrics + acoustics), lyrics (BM25 only), none")
      ->check(CLI::IsMember({"agra", "lyrics", "none"}));
  cmd->add_option("--top-k", o->top_k, "Exemplar lines retrieved per query line")->check(CLI::Range(1, 100));
  add_llm_options(cmd, &o->llm);
  add_seed_option(cmd, &o->seed);
  add_output_option(cmd, &o->output, "motion subtitles (.srt)");
  cmd->add_option("--trace", o->trace, "Write each Sing-CoT step's input, output and validation to this JSON file");
  registry.add(cmd, [o] { not_built("subtitles"); });
}

}  // namespace t2s::cli
