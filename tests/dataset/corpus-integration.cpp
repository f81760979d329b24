// Issue acceptance for the synthetic corpus and the dataset builder: `synth --songs 12`, then
// `dataset build`, then `dataset stats`, on real Festival audio.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "think2sing/annotate/annotator.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/eval/beat-alignment.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/text-file.h"
#include "think2sing/motion/motion-file.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

// ctest runs every test in its own process, possibly in parallel: the corpus is made once
// (test::shared_test_data) and reused while the binary that made it is unchanged.
class Corpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = test::shared_test_data("corpus-integration",
                                  {"synth --songs 12 --seed 5 --lyric-overlap -o {root}/corpus", "dataset build {root}/corpus -o {root}/data",
                                   "dataset stats {root}/data -o {root}/stats"},
                                  &setup_error);
    if (setup_error.empty()) stats = nlohmann::json::parse(test::read_file(root / "stats" / "stats.json"));
  }
  void SetUp() override { ASSERT_TRUE(setup_error.empty()) << setup_error; }
  static fs::path root;
  static nlohmann::json stats;
  static std::string setup_error;
};
fs::path Corpus::root;
nlohmann::json Corpus::stats;
std::string Corpus::setup_error;

TEST_F(Corpus, StatsShowTheCoverageThePaperNeeds) {
  EXPECT_EQ(stats["clips"].get<int>(), 12);
  EXPECT_GE(stats["singers"].get<int>(), 8);
  for (const char* region : {"eyebrows", "eyes", "mouth", "neck"}) {
    EXPECT_GT(stats["subtitles_per_region"][region].get<int>(), 0) << region;
  }
  const auto& m = stats["subtitles_per_meaning"];
  auto has_prefix = [&](const std::string& prefix) {
    for (auto it = m.begin(); it != m.end(); ++it)
      if (it.key().rfind(prefix, 0) == 0 && it.value().get<int>() > 0) return true;
    return false;
  };
  EXPECT_TRUE(has_prefix("eyebrows:") && (has_prefix("eyebrows:brow_raise:slightly") || has_prefix("eyebrows:brow_lower:slightly")))
      << m.dump();
  EXPECT_TRUE(has_prefix("eyebrows:brow_raise:strongly") || has_prefix("eyebrows:brow_lower:strongly")) << m.dump();
  EXPECT_TRUE(has_prefix("mouth:smile_singing:slightly") || has_prefix("mouth:smile_closed:slightly") || has_prefix("mouth:frown:slightly"))
      << m.dump();
  EXPECT_TRUE(has_prefix("mouth:smile_singing:strongly") || has_prefix("mouth:smile_closed:strongly") || has_prefix("mouth:frown:strongly"))
      << m.dump();
  EXPECT_TRUE(has_prefix("eyes:eye_widen")) << m.dump();
  EXPECT_TRUE(has_prefix("eyes:eye_squint")) << m.dump();
  EXPECT_TRUE(has_prefix("eyes:eye_close")) << m.dump();
  int neck_meanings = 0;
  for (auto it = m.begin(); it != m.end(); ++it) neck_meanings += it.key().rfind("neck:", 0) == 0;
  EXPECT_GE(neck_meanings, 3) << m.dump();
  // Songs have instrumental intros, bridges and outros on purpose (a real song's), so a few
  // segments are non-vocal: 0.104 on these 12 songs, 0.108 on 40 (the paper's SingMoSub: 0.018).
  EXPECT_LT(stats["silence_rate"].get<double>(), 0.15);
  EXPECT_GE(stats["test_clips"].get<int>(), 1);
  EXPECT_TRUE(fs::exists(root / "stats" / "subtitles.svg"));
  EXPECT_TRUE(fs::exists(root / "stats" / "displacement.svg"));
}

TEST_F(Corpus, SameSeedGivesByteIdenticalFiles) {
  auto again = test::scratch_dir("corpus-again");
  auto r = test::run_think2sing("-q synth --songs 2 --seed 5 --lyric-overlap -o " + again.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* clip : {"song-0000", "song-0001"}) {
    for (const char* file : {"motion.npz", "lyrics.lrc"}) {
      EXPECT_EQ(test::read_file(root / "corpus" / clip / file), test::read_file(again / clip / file)) << clip << "/" << file;
    }
  }
  // A different seed gives a different corpus.
  auto other = test::scratch_dir("corpus-other");
  r = test::run_think2sing("-q synth --songs 1 --seed 6 --lyric-overlap -o " + other.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(test::read_file(root / "corpus/song-0000/lyrics.lrc"), test::read_file(other / "song-0000/lyrics.lrc"));
}

TEST_F(Corpus, TheAudioReallyIsSung) {
  // Median |f0 - note| over each line's voiced frames, against the score's notes.
  int lines = 0, good = 0;
  for (const auto& e : fs::directory_iterator(root / "corpus")) {
    if (!e.is_directory() || e.path().filename().string()[0] == '.') continue;
    auto meta = nlohmann::json::parse(read_text_file(e.path() / "meta.json"));
    auto features = read_frame_features(root / "data" / "clips" / e.path().filename() / "features.t2sf");
    std::map<int, std::vector<double>> err;
    for (const auto& n : meta["notes"]) {
      double a = n[0].get<double>(), b = n[1].get<double>();
      int midi = n[2].get<int>(), line = n[3].get<int>();
      for (std::size_t k = static_cast<std::size_t>(std::ceil(a * features.fps)); k < features.frames() && k / features.fps < b; ++k) {
        if (features.f0_hz[k] <= 0) continue;
        err[line].push_back(std::abs(69.0 + 12.0 * std::log2(features.f0_hz[k] / 440.0) - midi));
      }
    }
    for (auto& [line, v] : err) {
      ++lines;
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      double med = v[v.size() / 2];
      good += med < 1.0;
      if (med >= 1.0) std::printf("%s line %d: median |f0 - note| %.2f semitones\n", e.path().filename().c_str(), line, med);
    }
  }
  EXPECT_GT(lines, 50);
  // The f0 is the mix's (through the vocal front end): where the voice sings under a loud band a
  // few lines are off; nine in ten must follow the score within a semitone.
  EXPECT_GE(good, 0.9 * lines) << good << " of " << lines << " lines";
}

// "all" is every clip of the index once, in name order: the train and test splits together.
TEST_F(Corpus, SplitAllListsTrainAndTestClipsOnce) {
  auto expected = dataset_clips(root / "data", "train");
  const auto test = dataset_clips(root / "data", "test");
  ASSERT_FALSE(expected.empty());
  ASSERT_FALSE(test.empty());
  expected.insert(expected.end(), test.begin(), test.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(dataset_clips(root / "data", "all"), expected);
}

TEST_F(Corpus, LyricEmotionDrivesTheFaceAndHeadFollowsTheBeat) {
  auto head = load_head_model("t2s-head-v1");
  const auto& names = head->expression_names();
  const auto sl = static_cast<std::size_t>(std::find(names.begin(), names.end(), "mouthSmileLeft") - names.begin());
  const auto sr = static_cast<std::size_t>(std::find(names.begin(), names.end(), "mouthSmileRight") - names.begin());
  double joy = 0, joy_n = 0, sad = 0, sad_n = 0, ba = 0, ba_shuffled = 0;
  int clips = 0;
  std::mt19937_64 rng(1);
  for (const auto& name : dataset_clips(root / "data", "train")) {
    auto record = read_clip_record(root / "data" / "clips" / name / "record.json");
    auto meta = nlohmann::json::parse(read_text_file(root / "corpus" / name / "meta.json"));
    auto m = read_motion(root / "corpus" / name / "motion.npz");
    for (const auto& l : meta["lines"]) {
      const std::string emo = l["emotion"];
      for (std::size_t t = static_cast<std::size_t>(l["start"].get<double>() * m.fps); t < m.frames() && t < l["end"].get<double>() * m.fps; ++t) {
        double s = 0.5 * (m.expression[t * m.num_expressions + sl] + m.expression[t * m.num_expressions + sr]);
        if (emo == "joyful") joy += s, joy_n += 1;
        if (emo == "sad") sad += s, sad_n += 1;
      }
    }
    // Beat alignment of the ground truth against the mix's tracked beats, and a control with
    // the music beats shifted by random fractions of a beat period.
    auto lm = head->sequence_landmarks(m, {});
    auto beats = motion_beat_frames(lm, m.frames());
    ba += beat_alignment(beats, record.beats, m.fps);
    double period = record.tempo_bpm > 0 ? 60.0 / record.tempo_bpm : 0.5;
    double control = 0;
    for (int k = 0; k < 10; ++k) {
      double shift = std::uniform_real_distribution<double>(0.25, 0.75)(rng) * period;
      std::vector<double> shifted;
      for (double b : record.beats) shifted.push_back(b + shift);
      control += beat_alignment(beats, shifted, m.fps) / 10.0;
    }
    ba_shuffled += control;
    ++clips;
  }
  ASSERT_GT(joy_n, 0);
  ASSERT_GT(sad_n, 0);
  EXPECT_GE(joy / joy_n, 2.0 * (sad / sad_n)) << "joyful " << joy / joy_n << " sad " << sad / sad_n;
  EXPECT_GT(ba / clips, ba_shuffled / clips) << "GT BA " << ba / clips << " vs shifted control " << ba_shuffled / clips;
  std::printf("[ metrics  ] mouthSmile joyful %.3f sad %.3f; BA GT %.4f vs shifted %.4f over %d clips\n", joy / joy_n, sad / sad_n,
              ba / clips, ba_shuffled / clips, clips);
}

// Issue 18 (intensity words): the annotator's "slightly" and "strongly" must mean different heights
// in the corpus a model learns from, or the model draws both alike. Over the corpus' annotated
// smiles while singing, frowns and brow raises, the mean peak of the strong events is at least 0.3
// above that of the slight ones (on `synth --songs 8 --seed 5` it was 0.22, 0.12 and 0.22 while a
// height was emotion x expressiveness, a continuous range the annotator's threshold fell inside).
TEST_F(Corpus, StrongAndSlightExpressionsDifferInHeight) {
  auto head = load_head_model("t2s-head-v1");
  std::map<std::string, std::pair<double, int>> peak;    // "kind:intensity" -> (sum, count)
  std::map<std::string, std::pair<double, int>> change;  // "kind:slightly" -> (sum of au_change, count)
  std::vector<double> sway_peaks;                         // degrees
  for (const auto& entry : fs::directory_iterator(root / "corpus")) {
    if (!fs::exists(entry.path() / "motion.npz")) continue;
    const Annotation a = annotate_motion(*head, read_motion(entry.path() / "motion.npz"), {});
    for (const auto& e : a.events) {
      if (e.meaning.region == Region::kNeck &&
          std::find(e.meaning.kinds.begin(), e.meaning.kinds.end(), MotionKind::kSway) != e.meaning.kinds.end())
        sway_peaks.push_back(e.measurements.at("peak_degrees"));
      if (e.meaning.kinds.empty() || e.meaning.intensity == MotionIntensity::kNone) continue;
      const std::string key = std::string(motion_kind_name(e.meaning.kinds.front())) + ":" +
                              (e.meaning.intensity == MotionIntensity::kStrongly ? "strongly" : "slightly");
      peak[key].first += e.measurements.at("au_peak");
      ++peak[key].second;
      if (e.meaning.intensity == MotionIntensity::kSlightly) {
        change[key].first += e.measurements.at("au_change");
        ++change[key].second;
      }
    }
  }
  for (const char* kind : {"smile_singing", "frown", "brow_raise"}) {
    const auto& strong = peak[std::string(kind) + ":strongly"];
    const auto& slight = peak[std::string(kind) + ":slightly"];
    ASSERT_GE(strong.second, 5) << kind;
    ASSERT_GE(slight.second, 5) << kind;
    const double s = strong.first / strong.second, w = slight.first / slight.second;
    std::printf("[ metrics  ] %s: mean peak strongly %.3f (%d events), slightly %.3f (%d)\n", kind, s, strong.second, w,
                slight.second);
    EXPECT_GE(s - w, 0.3) << kind << ": strongly " << s << ", slightly " << w;
    // A slight event rises to the middle of the annotator's "slightly" band (0.25-0.5), so that a
    // model's small overshoot or shortfall keeps its word: slight frowns measured 0.42 on average and
    // the Intensity2Motion oracle read half of them as "strongly" before the frown's height was set
    // by its measured AU (synth/performer.cpp).
    const auto& c = change[std::string(kind) + ":slightly"];
    const double mid = c.first / c.second;
    std::printf("[ metrics  ] %s: mean rise of the slight events %.3f\n", kind, mid);
    EXPECT_NEAR(mid, 0.375, 0.035) << kind;
  }
  // The same for the neck: a sway is three or more excursions past 10 degrees on alternate sides
  // (annotate/neck-events.cpp), and at 10-13 degrees a generated sway slightly off centre read as a
  // one-sided turn (53 of 123 held-out sways of the eighth retrain), so the corpus' sways clear it.
  ASSERT_GE(sway_peaks.size(), 20u);
  std::sort(sway_peaks.begin(), sway_peaks.end());
  const double p10 = sway_peaks[sway_peaks.size() / 10];
  std::printf("[ metrics  ] %zu sways, peak p10 %.1f, median %.1f degrees\n", sway_peaks.size(), p10,
              sway_peaks[sway_peaks.size() / 2]);
  EXPECT_GE(p10, 13.0);
}

TEST_F(Corpus, RebuildSkipsFinishedClipsAndShardsMerge) {
  auto r = test::run_think2sing("dataset build " + (root / "corpus").string() + " -o " + (root / "data").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 clips processed, 12 already done"), std::string::npos) << r.output;
  // a clip whose subtitles another generation of the annotation rules made is made again
  const std::vector<std::string> clips = dataset_clips(root / "data", "all");
  ASSERT_FALSE(clips.empty());
  const fs::path record = root / "data" / "clips" / clips.front() / "record.json";
  EXPECT_EQ(read_clip_record(record).annotator_version, kAnnotatorVersion);
  auto old_rules = nlohmann::json::parse(test::read_file(record));
  old_rules.erase("annotator_version");  // as a record from before the field: version 1
  test::write_file(record, old_rules.dump(1));
  r = test::run_think2sing("dataset build " + (root / "corpus").string() + " -o " + (root / "data").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 clips processed, 11 already done"), std::string::npos) << r.output;
  EXPECT_EQ(read_clip_record(record).annotator_version, kAnnotatorVersion);
  for (int i = 0; i < 2; ++i) {
    r = test::run_think2sing("-q dataset build " + (root / "corpus").string() + " --shard " + std::to_string(i) + "/2 -o " +
                             (root / ("shard" + std::to_string(i))).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(read_clip_records(root / "shard0").size(), 6u);
  r = test::run_think2sing("-q dataset merge " + (root / "shard0").string() + " " + (root / "shard1").string() + " -o " +
                           (root / "merged").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(dataset_clips(root / "merged", "train"), dataset_clips(root / "data", "train"));
  EXPECT_EQ(dataset_clips(root / "merged", "test"), dataset_clips(root / "data", "test"));
}

// --features-from: the model's features from the mix or from the vocal estimate of the mix, while
// the lines and the subtitles stay the vocal's (the same bytes as the default build's).
TEST_F(Corpus, FeaturesFromTheMixOrItsVocalEstimateLeaveTheLinesAlone) {
  const auto clips = dataset_clips(root / "data", "train");
  ASSERT_FALSE(clips.empty());
  const std::string clip = clips.front();
  const fs::path one = root / "one-clip";
  fs::create_directories(one);
  fs::copy(root / "corpus" / clip, one / clip, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  ASSERT_TRUE(fs::exists(one / clip / "mix.wav"));
  const FrameFeatures vocal = read_frame_features(root / "data" / "clips" / clip / "features.t2sf");
  std::map<std::string, FrameFeatures> features;
  for (const std::string from : {"mix", "separated"}) {
    const fs::path out = root / ("features-" + from);
    fs::remove_all(out);  // a finished clip would be skipped
    const auto r = test::run_think2sing("-q dataset build " + one.string() + " --features-from " + from + " -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* file : {"lines.srt", "subtitles.srt"}) {  // analysis.json names its source folder
      EXPECT_EQ(read_text_file(out / "clips" / clip / file), read_text_file(root / "data" / "clips" / clip / file)) << from << " " << file;
    }
    features[from] = read_frame_features(out / "clips" / clip / "features.t2sf");
    EXPECT_EQ(features[from].frames(), vocal.frames()) << from;
  }
  // Three different hearings of the song: mean loudness differs (the band adds level, the estimate removes some).
  auto mean_loudness = [](const FrameFeatures& f) {
    double s = 0.0;
    for (float v : f.loudness_dbfs) s += v;
    return s / static_cast<double>(f.loudness_dbfs.size());
  };
  EXPECT_GT(std::abs(mean_loudness(features["mix"]) - mean_loudness(vocal)), 0.5);
  EXPECT_GT(std::abs(mean_loudness(features["separated"]) - mean_loudness(features["mix"])), 0.5);
  const auto r = test::run_think2sing("-q dataset build " + one.string() + " --features-from stems -o " + (root / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// synth --lyric-disjoint: test songs sing only lines no training song sings, and `dataset build`
// keeps the corpus' split instead of shuffling songs (issue 18: held-out songs whose lyric lines
// never occur in training).
TEST(LyricDisjointCorpus, NoTestLineIsSungInTraining) {
  std::string error;
  const fs::path root = test::shared_test_data(
      "lyric-disjoint-corpus",
      {"synth --songs 12 --seed 1 --lyric-disjoint -o {root}/corpus", "dataset build {root}/corpus -o {root}/data"}, &error);
  ASSERT_TRUE(error.empty()) << error;
  std::set<std::string> train_lines, test_lines;
  std::size_t test_songs = 0;
  for (const auto& r : read_clip_records(root / "data")) {
    const auto meta = nlohmann::json::parse(test::read_file(root / "corpus" / r.name / "meta.json"));
    EXPECT_EQ(r.split, meta.at("split").get<std::string>()) << r.name;
    for (const auto& l : r.lines) (r.split == "test" ? test_lines : train_lines).insert(l.text);
    test_songs += r.split == "test";
  }
  EXPECT_EQ(test_songs, 2u);  // every 10th song by the seed: 2 of these 12
  ASSERT_FALSE(test_lines.empty());
  ASSERT_GT(train_lines.size(), test_lines.size());
  for (const auto& l : test_lines) EXPECT_EQ(train_lines.count(l), 0u) << "'" << l << "' is sung in training too";
  // the index's split is the corpus' own
  const auto test = dataset_clips(root / "data", "test");
  EXPECT_EQ(test.size(), test_songs);
}

// Issue 39: `synth` without a flag is lyric-disjoint (it put 4 test lines of `--songs 40 --seed 5150`
// into training when it was not), and a small corpus still holds out a song.
TEST(LyricDisjointCorpus, IsTheDefaultAndASmallCorpusHoldsOutASong) {
  const fs::path root = test::scratch_dir("default-split");
  const auto r = test::run_think2sing("-q synth --songs 4 --seed 5150 --lines-per-song 4-5 -o " + (root / "corpus").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<std::string> train_lines, test_lines;
  int test_songs = 0;
  for (const auto& clip : fs::directory_iterator(root / "corpus")) {
    if (!fs::exists(clip.path() / "meta.json")) continue;
    const auto meta = nlohmann::json::parse(test::read_file(clip.path() / "meta.json"));
    ASSERT_TRUE(meta.contains("split")) << clip.path();
    const bool test = meta["split"] == "test";
    test_songs += test;
    for (const auto& l : meta.at("lines")) (test ? test_lines : train_lines).insert(l.at("text").get<std::string>());
  }
  EXPECT_GE(test_songs, 1);
  EXPECT_LT(test_songs, 4);
  ASSERT_FALSE(test_lines.empty());
  for (const auto& l : test_lines) EXPECT_EQ(train_lines.count(l), 0u) << "'" << l << "' is sung in training too";
  // --lyric-overlap turns it off: no split recorded
  const auto o = test::run_think2sing("-q synth --songs 1 --seed 5150 --lines-per-song 4-5 --lyric-overlap -o " +
                                      (root / "overlap").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const auto& clip : fs::directory_iterator(root / "overlap"))
    if (fs::exists(clip.path() / "meta.json"))
      EXPECT_FALSE(nlohmann::json::parse(test::read_file(clip.path() / "meta.json")).contains("split"));
}

}  // namespace
}  // namespace t2s
