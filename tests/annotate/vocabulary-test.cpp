#include <gtest/gtest.h>

#include <map>
#include <set>

#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/annotate/vocabulary.h"

namespace t2s {
namespace {

TEST(Vocabulary, ParsesEveryPaperPhrase) {
  auto brow = parse_meaning(Region::kEyebrows, "Furrow heavily");
  ASSERT_TRUE(brow);
  EXPECT_EQ(brow->kinds, std::vector<MotionKind>{MotionKind::kBrowLower});
  EXPECT_EQ(brow->intensity, MotionIntensity::kStrongly);
  auto smile = parse_meaning(Region::kMouth, "smile with parted lips a little");
  ASSERT_TRUE(smile);
  EXPECT_EQ(smile->kinds, std::vector<MotionKind>{MotionKind::kSmileSinging});
  EXPECT_EQ(smile->intensity, MotionIntensity::kSlightly);
  EXPECT_EQ(parse_meaning(Region::kMouth, "soft-smile gently")->kinds, std::vector<MotionKind>{MotionKind::kSmileClosed});
  EXPECT_EQ(parse_meaning(Region::kMouth, "downturn mouth extremely")->kinds, std::vector<MotionKind>{MotionKind::kFrown});
  EXPECT_EQ(parse_meaning(Region::kEyes, "The eyes half-closed.")->kinds, std::vector<MotionKind>{MotionKind::kEyeSquint});
  EXPECT_EQ(parse_meaning(Region::kEyes, "the eyes shut")->kinds, std::vector<MotionKind>{MotionKind::kEyeClose});
  auto neck = parse_meaning(Region::kNeck, "The head lifts, turns left, leans right");
  ASSERT_TRUE(neck);
  EXPECT_EQ(neck->kinds, (std::vector<MotionKind>{MotionKind::kHeadUp, MotionKind::kTurnLeft, MotionKind::kTiltRight}));
  EXPECT_EQ(parse_meaning(Region::kNeck, "The head sway to the rhythm")->kinds, std::vector<MotionKind>{MotionKind::kSway});
}

TEST(Vocabulary, RejectsWordsOutsideTheVocabularyOrRegion) {
  EXPECT_FALSE(parse_meaning(Region::kEyebrows, "raise"));             // intensity missing
  EXPECT_FALSE(parse_meaning(Region::kEyebrows, "wiggle strongly"));   // unknown motion
  EXPECT_FALSE(parse_meaning(Region::kEyebrows, "smile strongly"));    // a mouth motion
  EXPECT_FALSE(parse_meaning(Region::kMouth, "smile enormously"));     // unknown adverb
  EXPECT_FALSE(parse_meaning(Region::kEyes, "The eyes roll."));
  EXPECT_FALSE(parse_meaning(Region::kNeck, "The head spins"));
  EXPECT_FALSE(parse_meaning(Region::kNeck, "turns left"));            // template prefix missing
}

TEST(Vocabulary, DescribeRoundTripsAndVariesSynonyms) {
  std::set<std::string> seen;
  for (Region r : kAllRegions) {
    MotionMeaning m;
    m.region = r;
    m.kinds = {r == Region::kEyebrows ? MotionKind::kBrowRaise : r == Region::kMouth ? MotionKind::kSmileSinging
               : r == Region::kEyes ? MotionKind::kEyeWiden : MotionKind::kTurnRight};
    if (r == Region::kNeck) m.kinds.push_back(MotionKind::kTiltLeft);
    m.intensity = (r == Region::kEyebrows || r == Region::kMouth) ? MotionIntensity::kStrongly : MotionIntensity::kNone;
    for (std::uint64_t v = 0; v < 20; ++v) {
      std::string d = describe(m, v);
      auto back = parse_meaning(r, d);
      ASSERT_TRUE(back) << d;
      EXPECT_EQ(*back, m) << d;
      seen.insert(d);
    }
    EXPECT_EQ(describe(m, 1, true), describe(m, 7, true));
  }
  EXPECT_EQ(describe({Region::kNeck, {MotionKind::kHeadDown, MotionKind::kTurnLeft}, MotionIntensity::kNone}, 0, true),
            "The head lowers, turns left");
  EXPECT_GT(seen.size(), 8u);  // synonyms vary with the seed
}

TEST(Validator, FindsEveryKindOfProblemWithLineNumbers) {
  std::vector<MotionSubtitle> subs = {
      {1.0, 2.0, Region::kMouth, "smile gently", 3},
      {1.5, 2.5, Region::kMouth, "frown strongly", 7},       // overlaps the smile
      {3.0, 3.2, Region::kEyes, "The eyes close.", 11},      // shorter than 0.5 s
      {4.0, 3.0, Region::kNeck, "The head turns left", 15},  // reversed
      {5.0, 6.0, Region::kEyebrows, "wiggle strongly", 19},  // vocabulary
      {9.0, 12.0, Region::kNeck, "The head drops", 23},      // past the clip end
      {6.0, 7.0, Region::kEyebrows, "raise slightly", 27},   // fine
  };
  ValidationRules rules;
  rules.duration = 10.0;
  auto issues = validate_subtitles(subs, rules);
  std::map<int, std::string> by_line;
  for (const auto& i : issues) by_line[i.line_number] += i.code + " ";
  EXPECT_EQ(by_line[7], "overlap ");
  EXPECT_EQ(by_line[11], "too_short ");
  EXPECT_EQ(by_line[15], "reversed ");
  EXPECT_EQ(by_line[19], "vocabulary ");
  EXPECT_EQ(by_line[23], "outside_clip ");
  EXPECT_EQ(by_line.count(3), 0u);
  EXPECT_EQ(by_line.count(27), 0u);
  EXPECT_EQ(issues.size(), 5u);
  EXPECT_EQ(format_issue(issues.front(), "subs.srt").rfind("subs.srt:7: mouth: overlaps", 0), 0u) << format_issue(issues.front(), "subs.srt");
  EXPECT_TRUE(validate_subtitles({subs[0], subs[6]}, rules).empty());
}

}  // namespace
}  // namespace t2s
