// The offline Sing-CoT pieces: the emotion lexicon with negation, vocabulary normalisation,
// plausibility checks, constraint repair, the validator-driven feedback loop, event F1.
#include <gtest/gtest.h>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/reasoning/emotion-lexicon.h"
#include "think2sing/reasoning/llm-client.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/reasoning/subtitle-match.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

AcousticDescriptors levels(Level v, Level p, Level r) {
  AcousticDescriptors d;
  d.volume = v;
  d.pitch = p;
  d.rate = r;
  return d;
}

TEST(EmotionLexicon, CoversFiveHundredWordsAndHandlesNegation) {
  EXPECT_GE(lexicon_size(), 500u);
  ASSERT_TRUE(lexicon_affect("happy"));
  EXPECT_GT(lexicon_affect("happy")->valence, 0.5);
  EXPECT_TRUE(lexicon_affect("dreams"));  // plural folded
  EXPECT_FALSE(lexicon_affect("xylophone"));
  const Affect happy = lyric_affect("I am so happy tonight");
  const Affect not_happy = lyric_affect("I am not happy tonight");
  const Affect dont_cry = lyric_affect("don't you cry");
  EXPECT_GT(happy.valence, 0.0);
  EXPECT_LT(not_happy.valence, 0.0);
  EXPECT_GT(not_happy.valence, -happy.valence);  // negation damps
  EXPECT_GT(dont_cry.valence, 0.0);
  EXPECT_EQ(lyric_affect("the table and the chair").hits, 0);
}

TEST(EmotionLexicon, AcousticArousalSeparatesEmotionsOfTheSameValence) {
  const Affect love = lyric_affect("i love you my darling");
  const Affect rage = lyric_affect("i scream with rage and hate");
  const Affect tears = lyric_affect("tears of sorrow all alone");
  EXPECT_EQ(classify_affect(rage, acoustic_arousal(levels(Level::kHigh, Level::kHigh, Level::kHigh))), Emotion::kAngry);
  EXPECT_EQ(classify_affect(tears, acoustic_arousal(levels(Level::kLow, Level::kLow, Level::kLow))), Emotion::kSad);
  EXPECT_EQ(classify_affect(love, acoustic_arousal(levels(Level::kLow, Level::kLow, Level::kLow))), Emotion::kTender);
  EXPECT_EQ(classify_affect(lyric_affect("dance and celebrate with joy"), acoustic_arousal(levels(Level::kHigh, Level::kHigh, Level::kHigh))),
            Emotion::kJoyful);
  EXPECT_EQ(classify_affect(lyric_affect("the table and the chair"), 0.9), Emotion::kNeutral);
  EXPECT_DOUBLE_EQ(acoustic_arousal(AcousticDescriptors{}), 0.5);
}

TEST(Normalisation, MapsLooseWordingIntoTheVocabulary) {
  EXPECT_EQ(normalise_description(Region::kMouth, "smiles softly"), "smile slightly");
  EXPECT_EQ(normalise_description(Region::kEyes, "eyes closed"), "The eyes close.");
  EXPECT_EQ(normalise_description(Region::kEyebrows, "raised"), "raise slightly");
  EXPECT_EQ(normalise_description(Region::kMouth, "frown a little"), "frown slightly");
  EXPECT_FALSE(normalise_description(Region::kNeck, "The head dances happily"));
}

TEST(Plausibility, FindsFlipsLongClosuresAndRepetition) {
  SingCotInput in;
  in.duration = 30.0;
  std::vector<MotionSubtitle> subs = {
      {1.0, 1.3, Region::kEyebrows, "raise strongly", 0}, {1.3, 3.0, Region::kEyebrows, "lower strongly", 0},
      {4.0, 5.0, Region::kEyebrows, "raise strongly", 0}, {5.0, 6.0, Region::kEyebrows, "lower strongly", 0},  // held: fine
      {2.0, 14.0, Region::kEyes, "The eyes close.", 0}};
  for (int i = 0; i < 4; ++i) subs.push_back({20.0 + i, 20.5 + i, Region::kMouth, "smile slightly", 0});
  auto f = check_subtitles(in, subs, ValidationRules{});
  auto has = [&](const std::string& code) {
    return std::any_of(f.begin(), f.end(), [&](const Finding& x) { return x.code == code; });
  };
  EXPECT_EQ(std::count_if(f.begin(), f.end(), [](const Finding& x) { return x.code == "conflict"; }), 1);
  EXPECT_TRUE(has("duration"));
  EXPECT_TRUE(has("repetition"));
  EXPECT_LT(validation_score(f), 0.8);
}

TEST(Repair, LeavesSubtitlesThatPassTheValidator) {
  ValidationRules rules;
  rules.duration = 10.0;
  std::vector<MotionSubtitle> subs = {
      {1.0, 1.3, Region::kMouth, "smile slightly", 0},   {1.2, 2.5, Region::kMouth, "frown strongly", 0},  // overlap + flicker
      {3.0, 3.1, Region::kMouth, "smile slightly", 0},                                                      // too short
      {4.0, 3.0, Region::kNeck, "The head lifts", 0},                                                       // reversed
      {9.5, 12.0, Region::kEyes, "The eyes widen.", 0},                                                     // past the end
      {5.0, 6.0, Region::kEyebrows, "smiles softly", 0},                                                    // not a brow motion
      {1.0, 2.0, Region::kEyebrows, "raised", 0}};
  SingCotInput in;
  in.duration = 10.0;
  ASSERT_FALSE(validate_subtitles(subs, rules).empty());
  auto fixed = repair_subtitles(subs, rules);
  EXPECT_TRUE(validate_subtitles(fixed, rules).empty());
  auto findings = check_subtitles(in, fixed, rules);
  EXPECT_TRUE(std::none_of(findings.begin(), findings.end(), [](const Finding& f) { return f.error; }));
  bool has_raise = false;
  for (const auto& s : fixed) has_raise |= s.region == Region::kEyebrows && s.description == "raise slightly";
  EXPECT_TRUE(has_raise);
}

TEST(Repair, MergesAdjacentEventsOfTheSameMeaning) {
  auto m = merge_adjacent({{1.0, 2.0, Region::kEyes, "The eyes close.", 0}, {2.2, 3.0, Region::kEyes, "The eyes shut.", 0},
                           {3.1, 4.0, Region::kEyes, "The eyes widen.", 0}});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].end, 3.0);
}

// A two-line index for one query line: the best exemplar (shared lyric) and a second one.
AgraIndex feedback_index(const std::string& name, const MotionSubtitle& best, const MotionSubtitle& second) {
  const fs::path dir = test::scratch_dir(name);
  std::vector<ClipRecord> records;
  for (int i = 0; i < 2; ++i) {
    ClipRecord r;
    r.name = "clip-" + std::to_string(i);
    r.song_id = "song-" + std::to_string(i);
    r.singer_id = "s";
    r.duration = 20.0;
    LineRecord l;
    l.start = 0.0;
    l.end = 10.0;
    l.text = i == 0 ? "sing along tonight" : "another song";
    l.emotion = "neutral";
    r.lines.push_back(l);
    r.subtitles.push_back(i == 0 ? best : second);
    records.push_back(r);
  }
  write_dataset_index(dir, records, 1);
  {
    Database db(dir / "index.sqlite", false);
    db.exec("UPDATE clips SET split = 'train'");
  }
  build_agra_index(dir);
  return AgraIndex(dir);
}

SingCotInput one_line(double start, double end, double duration) {
  SingCotInput in;
  in.duration = duration;
  AnalyzedLine line;
  line.start = start;
  line.end = end;
  line.text = "sing along tonight";
  in.lines.push_back(line);
  return in;
}

// The best exemplar keeps the eyes shut 8 s of a 10 s line, 9.6 s once warped onto a 12 s line:
// round 1 fails ("duration"), the feedback names the line, round 2 takes the next-best exemplar.
TEST(OfflineReasoner, FeedbackMovesARegionToItsNextBestExemplar) {
  AgraIndex index = feedback_index("offline-feedback-next", {1.0, 9.0, Region::kEyes, "The eyes close.", 0},
                                   {2.0, 6.0, Region::kEyes, "The eyes widen.", 0});
  const auto in = one_line(0.5, 12.5, 13.0);
  auto backend = make_offline_reasoner();
  auto r = run_sing_cot(in, &index, *backend, SingCotOptions{});
  EXPECT_EQ(r.passed_round, 2);
  ASSERT_EQ(r.trace["rounds"].size(), 2u);
  EXPECT_NE(r.trace["rounds"][1]["feedback"].get<std::string>().find("duration, line 1"), std::string::npos)
      << r.trace["rounds"][1]["feedback"];
  ASSERT_EQ(r.subtitles.size(), 1u);
  EXPECT_EQ(parse_meaning(Region::kEyes, r.subtitles[0].description), parse_meaning(Region::kEyes, "The eyes widen."));
  EXPECT_NEAR(r.subtitles[0].start, 2.9, 1e-9);  // 0.5 + 2.0 * 12 / 10
  EXPECT_NEAR(r.subtitles[0].end, 7.7, 1e-9);
  EXPECT_TRUE(validate_subtitles(r.subtitles, ValidationRules{13.0}).empty());
}

// A 0.6 s eyes event of a 10 s line is 0.3 s on a 5 s line, under the 0.5 s minimum: the draft
// grows it to the minimum around its centre (1.65 s), so round 1 passes with the exemplar's meaning.
// (On the issue-19 corpus every round 1 failed on warped neck turns this way: pass@1 was 0.)
TEST(OfflineReasoner, TheDraftGrowsAWarpedEventToItsRegionsMinimum) {
  AgraIndex index = feedback_index("offline-feedback-repair", {2.0, 2.6, Region::kEyes, "The eyes close.", 0},
                                   {2.0, 6.0, Region::kEyes, "The eyes widen.", 0});
  const auto in = one_line(0.5, 5.5, 6.0);
  auto backend = make_offline_reasoner();
  auto r = run_sing_cot(in, &index, *backend, SingCotOptions{});
  EXPECT_EQ(r.passed_round, 1) << r.trace["rounds"][0]["validation"].dump();
  ASSERT_EQ(r.subtitles.size(), 1u);
  EXPECT_EQ(parse_meaning(Region::kEyes, r.subtitles[0].description), parse_meaning(Region::kEyes, "The eyes close."));
  EXPECT_NEAR(r.subtitles[0].start, 1.4, 1e-9);
  EXPECT_NEAR(r.subtitles[0].end, 1.9, 1e-9);
  EXPECT_TRUE(validate_subtitles(r.subtitles, ValidationRules{6.0}).empty());
}

TEST(OfflineReasoner, WithoutRetrievalUsesTheEmotionCues) {
  SingCotInput in;
  in.duration = 5.0;
  AnalyzedLine line;
  line.start = 0.5;
  line.end = 4.0;
  line.text = "tears of sorrow all alone";
  line.descriptors = levels(Level::kLow, Level::kLow, Level::kLow);
  in.lines.push_back(line);
  auto backend = make_offline_reasoner();
  auto r = run_sing_cot(in, nullptr, *backend, SingCotOptions{});
  EXPECT_EQ(r.emotion.song, Emotion::kSad);
  EXPECT_EQ(r.passed_round, 1);
  bool lowered = false;
  for (const auto& s : r.subtitles)
    lowered |= s.region == Region::kEyebrows && parse_meaning(s.region, s.description) == parse_meaning(Region::kEyebrows, "lower slightly");
  EXPECT_TRUE(lowered);
}

// `subtitles --seed` (issue 21: it was never read): another seed words the same meanings with other
// synonyms; the same seed gives the same text.
TEST(OfflineReasoner, TheSeedPicksTheWordingNotTheMeanings) {
  SingCotInput in;
  in.duration = 9.0;
  for (double t : {0.5, 4.5}) {
    AnalyzedLine line;
    line.start = t;
    line.end = t + 3.5;
    line.text = "tears of sorrow all alone";
    line.descriptors = levels(Level::kLow, Level::kLow, Level::kLow);
    in.lines.push_back(line);
  }
  auto run = [&](std::uint64_t seed) { return run_sing_cot(in, nullptr, *make_offline_reasoner(seed), SingCotOptions{}).subtitles; };
  const auto a = run(0), b = run(7), again = run(7);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  bool worded_otherwise = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].region, b[i].region);
    EXPECT_EQ(parse_meaning(a[i].region, a[i].description), parse_meaning(b[i].region, b[i].description)) << a[i].description;
    EXPECT_EQ(b[i].description, again[i].description);
    worded_otherwise |= a[i].description != b[i].description;
  }
  EXPECT_TRUE(worded_otherwise);
}

TEST(SubtitleMatch, NeedsOverlapAndTheSameMeaning) {
  std::vector<MotionSubtitle> truth = {{1.0, 3.0, Region::kMouth, "smile slightly", 0}, {5.0, 6.0, Region::kEyes, "The eyes close.", 0}};
  std::vector<MotionSubtitle> pred = {{1.5, 3.5, Region::kMouth, "smile gently", 0},    // same meaning, IoU 0.6
                                      {5.0, 6.0, Region::kEyes, "The eyes widen.", 0},  // other meaning
                                      {9.0, 9.5, Region::kMouth, "smile slightly", 0}};  // no overlap
  auto c = match_events(pred, truth);
  EXPECT_EQ(c[static_cast<int>(Region::kMouth)].matched, 1);
  EXPECT_EQ(c[static_cast<int>(Region::kMouth)].predicted, 2);
  EXPECT_NEAR(c[static_cast<int>(Region::kMouth)].f1(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(c[static_cast<int>(Region::kEyes)].matched, 0);
  EXPECT_NEAR(temporal_iou(pred[0], truth[0]), 1.5 / 2.5, 1e-12);
}

TEST(JsonExtraction, ReadsFencesAndEmbeddedObjects) {
  EXPECT_EQ((*extract_json_object(R"({"a": 1})"))["a"], 1);
  EXPECT_EQ((*extract_json_object("Here you go:\n```json\n{\"a\": 2}\n```\nbye"))["a"], 2);
  EXPECT_EQ((*extract_json_object("Sure! {\"a\": \"}\", \"b\": 3} trailing"))["b"], 3);
  EXPECT_FALSE(extract_json_object("no json here"));
  EXPECT_FALSE(extract_json_object("[1, 2]"));
}

}  // namespace
}  // namespace t2s
