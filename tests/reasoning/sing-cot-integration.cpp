// Issue acceptance for AGRA + Sing-CoT on a synthetic corpus (24 songs, 3 held out): offline
// subtitles against the annotated ground truth, per-region event F1 (IoU >= 0.3, same meaning) for
// full AGRA, lyrics-only RAG and no retrieval, and pass@1/2/3 — with the corpus' own index and with
// the default model's; the weights `index build` fits; then the real `think2sing index build`,
// `index eval` and `think2sing subtitles` commands.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/model/model-bundle.h"
#include "think2sing/reasoning/retrieval-ablation.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/reasoning/subtitle-match.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

class SingCotCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = test::shared_test_data("sing-cot-integration",
                                  {"synth --songs 24 --seed 11 --lines-per-song 6-9 --lyric-overlap -o {root}/corpus", "dataset build {root}/corpus -o {root}/data",
                                   "index build {root}/data"},
                                  &setup_error);
  }
  void SetUp() override { ASSERT_TRUE(setup_error.empty()) << setup_error; }

  // The analysed lines of a clip as the dataset build measured them, discretised like an unseen
  // singer's (the index's global thresholds), and the annotated subtitles as ground truth.
  static std::pair<SingCotInput, std::vector<MotionSubtitle>> clip(const std::string& name, const AgraIndex& index) {
    const ClipRecord rec = read_clip_record(root / "data" / "clips" / name / "record.json");
    return {clip_query(rec, index.thresholds()), rec.subtitles};
  }

  static fs::path root;
  static std::string setup_error;
};
fs::path SingCotCorpus::root;
std::string SingCotCorpus::setup_error;

TEST_F(SingCotCorpus, RetrievalBeatsNoRetrievalOnHeldOutSongs) {
  AgraIndex index(root / "data" / "agra.sqlite");
  const auto test_clips = dataset_clips(root / "data", "test");
  ASSERT_GE(test_clips.size(), 2u);
  // The index holds training lines only.
  std::size_t train_lines = 0;
  for (const auto& name : dataset_clips(root / "data", "train"))
    train_lines += read_clip_record(root / "data" / "clips" / name / "record.json").lines.size();
  EXPECT_LE(index.size(), train_lines);

  AblationOptions options;
  const auto rows = run_retrieval_ablation(root / "data", index, {RetrievalMode::kAgra, RetrievalMode::kLyrics, RetrievalMode::kNone}, options);
  std::cout << "Offline Sing-CoT vs annotated subtitles, " << test_clips.size() << " held-out songs, the corpus' own index:\n"
            << ablation_markdown(rows);
  for (const auto& name : test_clips) {
    auto [in, truth] = clip(name, index);
    auto backend = make_offline_reasoner();
    const auto r = run_sing_cot(in, &index, *backend, SingCotOptions{});
    ValidationRules rules;
    rules.duration = in.duration;
    EXPECT_TRUE(validate_subtitles(r.subtitles, rules).empty()) << name;
  }
  // AGRA must beat the emotion cues alone. Lyrics-only against none is ordered on 24 unseen songs
  // (AgraBeatsLyricsOnlyRagOnTwentyFourUnseenSongs): on these 3 it went either way as the corpus
  // changed (0.145 vs 0.163 after the performer's eyes and closed smiles changed).
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_GT(rows[0].mean_f1(), rows[2].mean_f1());
  EXPECT_EQ(rows[0].songs, static_cast<int>(test_clips.size()));
}

TEST_F(SingCotCorpus, IndexBuildFitsTheAgraWeightsByLeaveOneSongOut) {
  AgraIndex index(root / "data" / "agra.sqlite");
  ASSERT_TRUE(index.tuned());
  EXPECT_NE(index.weights(), AgraWeights{});
  // The fit's own evidence, stored with the weights: leave-one-song-out F1 on the training split.
  Database db(root / "data" / "agra.sqlite", false);
  auto st = db.prepare("SELECT value FROM agra_meta WHERE key = 'weights_report'");
  ASSERT_TRUE(st.step());
  const auto report = nlohmann::json::parse(st.column_text(0));
  std::cout << "leave-one-song-out F1: fitted " << report["f1_fitted"]["mean"] << ", untuned " << report["f1_default_weights"]["mean"]
            << ", lyrics-only " << report["f1_lyrics_only"]["mean"] << "\n";
  EXPECT_GT(report["f1_fitted"]["mean"].get<double>(), report["f1_default_weights"]["mean"].get<double>());
  EXPECT_GT(report["f1_fitted"]["mean"].get<double>(), report["f1_lyrics_only"]["mean"].get<double>());
  // Those figures are measured on the queries the fit maximised. The check is on the training songs
  // it left out (every fourth of this small split), disjoint from the fit's queries. Measured on two
  // versions of this corpus: in-sample fitted 0.329 / 0.308 against untuned 0.253 / 0.237; held out
  // (5 songs) fitted 0.229 / 0.236, untuned 0.233 / 0.207, lyrics-only 0.224 / 0.260. So most of
  // the in-sample gain is the fit's own, and 5 songs cannot order the fit against lyrics-only
  // retrieval (AgraBeatsLyricsOnlyRagOnTwentyFourUnseenSongs does, on 24 unseen songs). What holds
  // out of sample, and is asserted: the fitted weights cost unseen songs nothing beyond noise
  // against the untuned ones.
  const auto& held = report["heldout"];
  const std::size_t train = dataset_clips(root / "data", "train").size();
  EXPECT_EQ(held["clips"].get<std::size_t>(), train / 4);
  EXPECT_EQ(report["clips"].get<std::size_t>() + held["clips"].get<std::size_t>(), train);
  std::cout << "held-out songs (" << held["clips"] << "): fitted " << held["f1_fitted"]["mean"] << ", untuned "
            << held["f1_default_weights"]["mean"] << ", lyrics-only " << held["f1_lyrics_only"]["mean"] << "\n";
  EXPECT_GT(held["f1_fitted"]["mean"].get<double>(), held["f1_default_weights"]["mean"].get<double>() - 0.02);
  EXPECT_GT(held["f1_fitted"]["mean"].get<double>(), 0.15);  // retrieval finds events in unseen songs at all
  // The protocol is reproducible: refitting gives the same weights.
  const WeightFit again = fit_agra_weights(root / "data", index, SingCotOptions{});
  EXPECT_EQ(again.best, index.weights());
}

// The acceptance ordering, on the configuration `subtitles` and `animate` use: the default
// model's shipped index (283 training songs of its own corpus, weights fitted there) queried by the
// 24 songs of this corpus, which that model never saw. Three test songs of a 24-song corpus (the
// test above) are too few to order two retrieval modes that differ by a few matched events.
TEST_F(SingCotCorpus, AgraBeatsLyricsOnlyRagOnTwentyFourUnseenSongs) {
  const auto model = find_default_model();
  ASSERT_TRUE(model.has_value());
  AgraIndex index(model->index);
  ASSERT_TRUE(index.tuned());
  AblationOptions options;
  options.split = "all";
  const auto rows = run_retrieval_ablation(root / "data", index, {RetrievalMode::kAgra, RetrievalMode::kLyrics, RetrievalMode::kNone}, options);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].songs, 24);
  std::cout << "Offline Sing-CoT vs annotated subtitles, 24 unseen songs, the default model's index:\n" << ablation_markdown(rows);
  EXPECT_GT(rows[0].mean_f1(), rows[1].mean_f1());  // full AGRA + Sing-CoT > lyrics-only RAG
  EXPECT_GT(rows[1].mean_f1(), rows[2].mean_f1());  // > no retrieval
}

TEST_F(SingCotCorpus, IndexEvalCommandPrintsTheAblationTable) {
  const fs::path out = test::scratch_dir("index-eval-command");
  auto r = test::run_think2sing("index eval " + (root / "data").string() + " -o " + (out / "ablation.md").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = test::read_file(out / "ablation.md");
  EXPECT_NE(md.find("| retrieval | eyebrows | eyes | mouth | neck | mean | pass@1 | pass@2 | pass@3 |"), std::string::npos) << md;
  for (const char* row : {"| agra |", "| lyrics |", "| none |"}) EXPECT_NE(md.find(row), std::string::npos) << md;
  EXPECT_NE(md.find("fitted by `index tune`"), std::string::npos) << md;
  r = test::run_think2sing("index eval " + (root / "data").string() + " --split nosuch");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no clip in split 'nosuch'"), std::string::npos) << r.output;
}

TEST_F(SingCotCorpus, SubtitlesCommandWritesValidSubtitlesAndATrace) {
  const auto test_clips = dataset_clips(root / "data", "test");
  ASSERT_FALSE(test_clips.empty());
  const fs::path song = root / "corpus" / test_clips[0];
  const fs::path out = test::scratch_dir("subtitles-command");
  const std::string common = (song / "mix.wav").string() + " --lyrics " + (song / "lyrics.lrc").string();
  auto r = test::run_think2sing("subtitles " + common + " --index " + (root / "data" / "agra.sqlite").string() + " -o " +
                                (out / "subs.srt").string() + " --trace " + (out / "trace.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| song | backend | pass@1 | pass@2 | pass@3 |"), std::string::npos) << r.output;
  const auto subs = load_motion_subtitles(out / "subs.srt");
  EXPECT_FALSE(subs.empty());
  EXPECT_TRUE(validate_subtitles(subs, ValidationRules{}).empty());
  const auto trace = nlohmann::json::parse(test::read_file(out / "trace.json"));
  EXPECT_EQ(trace["backend"], "offline");
  EXPECT_EQ(trace["retrieval"], "agra");
  ASSERT_GE(trace["rounds"].size(), 1u);
  const auto& steps = trace["rounds"][0]["steps"];
  ASSERT_EQ(steps.size(), 5u);
  for (const char* s : {"lyrics2emo", "agra", "emo2subs", "refine", "validate"}) {
    EXPECT_TRUE(std::any_of(steps.begin(), steps.end(), [&](const auto& x) { return x["step"] == s; })) << s;
  }
  EXPECT_TRUE(trace["rounds"][0]["validation"].contains("passed"));
  EXPECT_EQ(trace["rounds"].size(), static_cast<std::size_t>(trace["rounds_run"].get<int>()));

  // No LLM listening: retried, then the offline reasoner with a warning.
  r = test::run_command("THINK2SING_LLM_CACHE=" + (out / "llm-cache.sqlite").string() + " " + T2S_BINARY + " subtitles " + common +
                        " --retrieval none --llm-url http://127.0.0.1:9/v1 --llm-model m --llm-timeout 3 -o " + (out / "fallback.srt").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("falling back to the offline reasoner"), std::string::npos) << r.output;

  // Without --index: the embedded default model's index (models/think2sing-small.agra.sqlite).
  r = test::run_think2sing("subtitles " + common + " -o " + (out / "x.srt").string() + " --trace " +
                           (out / "default-index.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto default_trace = nlohmann::json::parse(test::read_file(out / "default-index.json"));
  EXPECT_NE(default_trace.at("index").get<std::string>().find("think2sing-small.agra.sqlite"), std::string::npos)
      << default_trace.at("index");
}

}  // namespace
}  // namespace t2s
