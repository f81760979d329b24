// The API's form of motion subtitles, the pickers' vocabulary and the validator's verdict.
#include <gtest/gtest.h>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/core/error.h"
#include "think2sing/server/subtitle-json.h"

namespace t2s {
namespace {
using nlohmann::json;

TEST(SubtitleJson, RoundTrips) {
  const std::vector<MotionSubtitle> subs = {{1.0, 2.5, Region::kMouth, "smile with parted lips extremely"},
                                            {0.5, 3.0, Region::kNeck, "The head turns left"},
                                            {4.0, 5.0, Region::kEyes, "The eyes dance."}};
  const json j = subtitles_to_json(subs);
  EXPECT_EQ(j[0]["region"], "mouth");
  EXPECT_EQ(j[0]["canonical"], "smile strongly");
  EXPECT_EQ(j[1]["canonical"], "The head turns left");
  EXPECT_TRUE(j[2]["canonical"].is_null());
  const auto back = subtitles_from_json(j);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].region, Region::kNeck);
  EXPECT_EQ(back[1].description, "The head turns left");
  EXPECT_DOUBLE_EQ(back[0].end, 2.5);
  EXPECT_EQ(back[1].line_number, 2);
}

TEST(SubtitleJson, MalformedEntriesNameTheirIndex) {
  try {
    subtitles_from_json(json::parse(R"([{"start":0,"end":1,"region":"mouth","description":"smile strongly"},
                                        {"start":"0","end":1,"region":"mouth","description":"x"}])"));
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("subtitles[1]: 'start'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(subtitles_from_json(json::parse(R"([{"start":0,"end":1,"region":"nose","description":"x"}])")), UserError);
  EXPECT_THROW(subtitles_from_json(json::object()), UserError);
}

TEST(SubtitleJson, VocabularyOffersEveryMotionOfEachRegionAndOnlyValidOnes) {
  const json v = vocabulary_json();
  for (const char* r : {"eyebrows", "eyes", "mouth", "neck"}) ASSERT_TRUE(v.contains(r)) << r;
  EXPECT_EQ(v["eyebrows"].size(), 4u);  // raise/lower x strongly/slightly
  EXPECT_EQ(v["mouth"].size(), 6u);     // smile/soft-smile/frown x strongly/slightly
  EXPECT_EQ(v["eyes"].size(), 3u);
  EXPECT_EQ(v["neck"].size(), 27u);     // 3 x 3 x 3 axis combinations less none, plus the sway
  bool has_smile_strongly = false;
  for (const auto& d : v["mouth"]) has_smile_strongly |= d == "smile strongly";
  EXPECT_TRUE(has_smile_strongly);
  for (const auto& [region, list] : v.items()) {
    for (const auto& d : list) EXPECT_TRUE(parse_meaning(*parse_region(region), d.get<std::string>())) << region << ": " << d;
  }
}

TEST(SubtitleJson, ValidationPointsAtTheEditedBlock) {
  const std::vector<MotionSubtitle> ok = subtitles_from_json(json::parse(
      R"([{"start":0,"end":2,"region":"mouth","description":"smile strongly"},
          {"start":2.5,"end":4,"region":"mouth","description":"frown slightly"}])"));
  EXPECT_TRUE(validation_json(ok, 10.0)["valid"].get<bool>());
  auto bad = ok;
  bad[1].description = "grin wildly";
  bad.push_back({1.0, 3.0, Region::kMouth, "smile slightly", 3});
  const json v = validation_json(bad, 10.0);
  EXPECT_FALSE(v["valid"].get<bool>());
  bool vocabulary = false, overlap = false;
  for (const auto& issue : v["issues"]) {
    if (issue["code"] == "vocabulary") vocabulary = issue["index"] == 1;
    if (issue["code"] == "overlap") overlap = true;
    EXPECT_FALSE(issue["message"].get<std::string>().empty());
  }
  EXPECT_TRUE(vocabulary) << v.dump();
  EXPECT_TRUE(overlap) << v.dump();
  EXPECT_FALSE(validation_json({{8.0, 12.0, Region::kMouth, "smile strongly", 1}}, 10.0)["valid"].get<bool>());
}

}  // namespace
}  // namespace t2s
