// AGRA index: building from a dataset index, the documented score order of the three modes, and
// the time warping of exemplar events onto a query line.
#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/retrieval/agra-index.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

LineRecord line(double start, double end, const std::string& text, const std::string& emotion) {
  LineRecord l;
  l.start = start;
  l.end = end;
  l.text = text;
  l.emotion = emotion;
  l.syllables = 5;
  l.descriptors.volume_dbfs = -20.0;
  l.descriptors.pitch_hz = 220.0;
  l.descriptors.rate_syllables_per_s = 3.0;
  return l;
}

// Three lines in three clips: A and B share the lyric, A and C share the acoustic levels.
fs::path make_dataset() {
  const fs::path dir = test::scratch_dir("agra-index");
  std::vector<ClipRecord> records;
  const char* texts[] = {"the fire burns tonight", "the fire burns tonight", "quiet river flowing"};
  const char* emotions[] = {"angry", "sad", "angry"};
  for (int i = 0; i < 3; ++i) {
    ClipRecord r;
    r.name = "clip-" + std::to_string(i);
    r.song_id = "song-" + std::to_string(i);
    r.singer_id = "singer";
    r.duration = 10.0;
    r.lines.push_back(line(1.0, 3.0, texts[i], emotions[i]));
    // One event inside the line, one crossing its end (kept in part), one outside it.
    r.subtitles.push_back({1.5, 2.5, Region::kMouth, "smile slightly", 0});
    r.subtitles.push_back({2.0, 5.0, Region::kNeck, "The head lifts", 0});
    r.subtitles.push_back({6.0, 7.0, Region::kEyes, "The eyes close.", 0});
    records.push_back(r);
  }
  write_dataset_index(dir, records, 1);
  Database db(dir / "index.sqlite", false);
  db.exec("UPDATE clips SET split = 'train'");
  db.exec("UPDATE lines SET volume_level = 'high', pitch_level = 'high', rate_level = 'high'");
  db.exec("UPDATE lines SET volume_level = 'low', pitch_level = 'low', rate_level = 'low' WHERE emotion = 'sad'");
  return dir;
}

TEST(AgraIndex, StoresEventsRelativeToTheLine) {
  const fs::path dir = make_dataset();
  EXPECT_EQ(build_agra_index(dir), 3u);
  AgraIndex index(dir);
  EXPECT_EQ(index.size(), 3u);
  EXPECT_EQ(index.thresholds().source, "global");
  AgraQuery q{1.0, 3.0, "quiet river", Level::kHigh, Level::kHigh, Level::kHigh, Emotion::kAngry, ""};
  auto r = index.query(q, RetrievalMode::kAgra, 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].text, "quiet river flowing");
  ASSERT_EQ(r[0].relative.size(), 2u);  // the eyes event lies outside the line
  EXPECT_EQ(r[0].relative[0].region, Region::kMouth);
  EXPECT_DOUBLE_EQ(r[0].relative[0].start, 0.5);
  EXPECT_DOUBLE_EQ(r[0].relative[0].end, 1.5);
  EXPECT_EQ(r[0].relative[1].region, Region::kNeck);
  EXPECT_DOUBLE_EQ(r[0].relative[1].start, 1.0);
  EXPECT_DOUBLE_EQ(r[0].relative[1].end, 2.0);  // clipped to the line end
}

TEST(AgraIndex, ScoreCombinesBm25LevelsAndEmotion) {
  const fs::path dir = make_dataset();
  build_agra_index(dir);
  AgraIndex index(dir);
  AgraQuery q{0.0, 2.0, "fire burns tonight", Level::kHigh, Level::kHigh, Level::kHigh, Emotion::kAngry, ""};
  // agra with the default weights (level 0.5, emotion 0.25): A = 1 + 0.5 + 0.25, B = 1 + 0 + 0, C = 0 + 0.5 + 0.25.
  auto agra = index.query(q, RetrievalMode::kAgra, 5);
  ASSERT_EQ(agra.size(), 3u);
  EXPECT_EQ(agra[0].clip, "clip-0");
  EXPECT_EQ(agra[1].clip, "clip-1");
  EXPECT_EQ(agra[2].clip, "clip-2");
  EXPECT_NEAR(agra[0].score, 1.75, 1e-9);
  EXPECT_NEAR(agra[1].score, 1.0, 1e-9);
  EXPECT_NEAR(agra[2].score, 0.75, 1e-9);
  EXPECT_EQ(agra[0].level_agreement, 3);
  EXPECT_TRUE(agra[0].emotion_match);
  EXPECT_EQ(agra[2].level_agreement, 3);
  EXPECT_DOUBLE_EQ(agra[2].bm25, 0.0);
  // Heavier acoustic weights put the acoustic match C above the lyric match B.
  auto acoustic = index.query(q, RetrievalMode::kAgra, 5, AgraWeights::uniform(1.0, 0.5));
  EXPECT_EQ(acoustic[1].clip, "clip-2");
  EXPECT_NEAR(acoustic[1].score, 1.5, 1e-9);
  // Without the emotion: A = 1.5, B = 1, C = 0.5.
  q.emotion.reset();
  auto no_emotion = index.query(q, RetrievalMode::kAgra, 5);
  EXPECT_NEAR(no_emotion[0].score, 1.5, 1e-9);
  EXPECT_NEAR(no_emotion[2].score, 0.5, 1e-9);
  // lyrics: BM25 only; C shares no word and is no candidate.
  auto lyrics = index.query(q, RetrievalMode::kLyrics, 5);
  ASSERT_EQ(lyrics.size(), 2u);
  EXPECT_EQ(lyrics[0].clip, "clip-0");
  EXPECT_EQ(lyrics[1].clip, "clip-1");
  EXPECT_TRUE(index.query(q, RetrievalMode::kNone, 5).empty());
  EXPECT_EQ(index.query(q, RetrievalMode::kAgra, 2).size(), 2u);
}

TEST(AgraIndex, EachRegionRanksWithItsOwnWeights) {
  const fs::path dir = make_dataset();
  build_agra_index(dir);
  AgraIndex index(dir);
  EXPECT_FALSE(index.tuned());
  EXPECT_EQ(index.weights(), AgraWeights{});
  AgraQuery q{0.0, 2.0, "fire burns tonight", Level::kHigh, Level::kHigh, Level::kHigh, Emotion::kSad, ""};
  // Eyebrows weigh pitch heavily, the mouth only the lyric: per region, A (lyric + levels) is
  // first; second is C (levels, no lyric) for the eyebrows but B (lyric, sad) for the mouth.
  AgraWeights w = AgraWeights::uniform(0.0, 0.0);
  w.regions[0].pitch = 2.0;
  auto r = index.query(q, RetrievalMode::kAgra, 2, w);
  ASSERT_EQ(r.size(), 3u);  // the union of each region's top 2
  auto region_order = [&](std::size_t region) {
    std::vector<std::string> clips;
    for (const auto& e : r) clips.push_back(e.clip);
    std::stable_sort(clips.begin(), clips.end(), [&](const std::string& a, const std::string& b) {
      auto score = [&](const std::string& c) { return std::find_if(r.begin(), r.end(), [&](auto& e) { return e.clip == c; })->region_score[region]; };
      return score(a) > score(b);
    });
    return clips;
  };
  EXPECT_EQ(region_order(0), (std::vector<std::string>{"clip-0", "clip-2", "clip-1"}));
  EXPECT_EQ(region_order(2)[1], "clip-1");
  EXPECT_NEAR(r[0].region_score[0], 3.0, 1e-9);
  EXPECT_NEAR(r[0].region_score[2], 1.0, 1e-9);
  EXPECT_NEAR(r[0].score, (3.0 + 1.0 + 1.0 + 1.0) / 4.0, 1e-9);

  // Duration similarity: 1 for equal lengths, 0 at a factor of 2.
  w = AgraWeights::uniform(0.0, 0.0);
  for (auto& rw : w.regions) rw.duration = 1.0;
  auto same = index.query({0.0, 2.0, "quiet", std::nullopt, std::nullopt, std::nullopt, std::nullopt, ""}, RetrievalMode::kAgra, 3, w);
  for (const auto& e : same) EXPECT_NEAR(e.duration_similarity, 1.0, 1e-9);
  auto twice = index.query({0.0, 4.0, "quiet", std::nullopt, std::nullopt, std::nullopt, std::nullopt, ""}, RetrievalMode::kAgra, 3, w);
  for (const auto& e : twice) EXPECT_NEAR(e.duration_similarity, 0.0, 1e-9);

  // Leaving a song out removes its lines from every mode.
  q.exclude_song = "song-0";
  for (RetrievalMode mode : {RetrievalMode::kAgra, RetrievalMode::kLyrics})
    for (const auto& e : index.query(q, mode, 5)) EXPECT_NE(e.clip, "clip-0");

  // Fitted weights are stored in the index and used by default.
  w.regions[3].emotion = 0.75;
  store_agra_weights(dir / "agra.sqlite", w, {{"note", "test"}});
  AgraIndex reopened(dir);
  EXPECT_TRUE(reopened.tuned());
  EXPECT_EQ(reopened.weights(), w);
  EXPECT_THROW(store_agra_weights(test::scratch_dir("agra-none") / "agra.sqlite", w, {}), UserError);
}

TEST(AgraIndex, ExemplarsAreTimeWarpedOntoTheQueryLine) {
  std::vector<RelativeEvent> ev = {{Region::kMouth, 0.5, 1.5, "smile slightly"}, {Region::kNeck, 1.0, 2.5, "The head lifts"}};
  auto w = warp_events(ev, 2.0, 10.0, 14.0);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0].start, 11.0);
  EXPECT_DOUBLE_EQ(w[0].end, 13.0);
  EXPECT_DOUBLE_EQ(w[1].start, 12.0);
  EXPECT_DOUBLE_EQ(w[1].end, 14.0);  // beyond the source line: clamped to its end
  EXPECT_TRUE(warp_events(ev, 0.0, 10.0, 14.0).empty());

  const fs::path dir = make_dataset();
  build_agra_index(dir);
  AgraIndex index(dir);
  auto r = index.query({20.0, 24.0, "river", Level::kHigh, Level::kHigh, Level::kHigh, std::nullopt, ""}, RetrievalMode::kLyrics, 1);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_EQ(r[0].events.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].events[0].start, 21.0);  // 0.5 s of a 2 s line -> 1 s of a 4 s line
  EXPECT_DOUBLE_EQ(r[0].events[0].end, 23.0);
}

TEST(AgraIndex, FtsQueryQuotesWords) {
  EXPECT_EQ(fts_query("Don't stop, me NOW!"), "\"dont\" OR \"stop\" OR \"me\" OR \"now\"");
  EXPECT_EQ(fts_query("  ...  "), "");
}

TEST(AgraIndex, MissingIndexIsAUserError) {
  EXPECT_THROW(AgraIndex(test::scratch_dir("agra-missing") / "agra.sqlite"), UserError);
  EXPECT_THROW(build_agra_index(test::scratch_dir("agra-missing-data")), UserError);
}

}  // namespace
}  // namespace t2s
