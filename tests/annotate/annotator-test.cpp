// Planted events on the built-in head (issue acceptance): a brow raise of known strength 2.0-3.5 s,
// a 1 s eye closure, a 0.2 s blink, a 25 degree head turn, a 12 degree alternating sway at 2 Hz and
// a 6 degree nod. Each must be annotated with the right region, meaning and intensity, boundaries
// within 0.15 s; the blink and the nod must produce nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "think2sing/annotate/annotator.h"
#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "test-support.h"

namespace t2s {
namespace {

constexpr float kFps = 30.0f;

// A smooth 0 -> 1 -> 0 envelope: raised-cosine ramps of `ramp` seconds centred on a and b.
float envelope(double t, double a, double b, double ramp) {
  auto step = [&](double x) {
    if (x <= -ramp / 2) return 0.0;
    if (x >= ramp / 2) return 1.0;
    return 0.5 - 0.5 * std::cos(M_PI * (x + ramp / 2) / ramp);
  };
  return static_cast<float>(step(t - a) * (1.0 - step(t - b)));
}

class PlantedMotion : public ::testing::Test {
 protected:
  void SetUp() override {
    head = load_head_model("t2s-head-v1");
    const auto& names = head->expression_names();
    auto col = [&](const std::string& n) {
      auto it = std::find(names.begin(), names.end(), n);
      EXPECT_NE(it, names.end()) << n;
      return static_cast<std::size_t>(it - names.begin());
    };
    brow_up = col("browInnerUp");
    brow_down_l = col("browDownLeft");
    brow_down_r = col("browDownRight");
    blink_l = col("eyeBlinkLeft");
    blink_r = col("eyeBlinkRight");
    smile_l = col("mouthSmileLeft");
    smile_r = col("mouthSmileRight");
  }

  MotionSequence blank(double seconds) {
    auto m = MotionSequence::zeros(static_cast<std::size_t>(seconds * kFps), head->num_expressions(), kFps, head->id());
    m.expression_names = head->expression_names();
    return m;
  }
  float& expr(MotionSequence& m, std::size_t t, std::size_t c) { return m.expression[t * m.num_expressions + c]; }
  void smile(MotionSequence& m, std::size_t t, float w) { expr(m, t, smile_l) = expr(m, t, smile_r) = w; }

  static const AnnotatedEvent* find(const Annotation& a, Region r) {
    for (const auto& e : a.events)
      if (e.subtitle.region == r) return &e;
    return nullptr;
  }
  // The events of region r, in time order.
  static std::vector<const AnnotatedEvent*> in_region(const Annotation& a, Region r) {
    std::vector<const AnnotatedEvent*> out;
    for (const auto& e : a.events)
      if (e.subtitle.region == r) out.push_back(&e);
    return out;
  }
  static int count(const Annotation& a, Region r) {
    return static_cast<int>(std::count_if(a.events.begin(), a.events.end(), [&](const auto& e) { return e.subtitle.region == r; }));
  }

  std::shared_ptr<const HeadModel> head;
  std::size_t brow_up = 0, brow_down_l = 0, brow_down_r = 0, blink_l = 0, blink_r = 0, smile_l = 0, smile_r = 0;
};

TEST_F(PlantedMotion, BrowRaiseOfKnownStrength) {
  for (float weight : {0.85f, 0.4f}) {
    auto m = blank(6.0);
    for (std::size_t t = 0; t < m.frames(); ++t) expr(m, t, brow_up) = weight * envelope(t / kFps, 2.0, 3.5, 0.3);
    auto a = annotate_motion(*head, m, {});
    ASSERT_EQ(count(a, Region::kEyebrows), 1) << annotation_to_json(a);
    const auto* e = find(a, Region::kEyebrows);
    EXPECT_EQ(e->meaning.kinds, std::vector<MotionKind>{MotionKind::kBrowRaise});
    EXPECT_EQ(e->meaning.intensity, weight > 0.5f ? MotionIntensity::kStrongly : MotionIntensity::kSlightly)
        << "weight " << weight << ": " << annotation_to_json(a);
    EXPECT_NEAR(e->subtitle.start, 2.0, 0.15);
    EXPECT_NEAR(e->subtitle.end, 3.5, 0.15);
    EXPECT_EQ(count(a, Region::kMouth) + count(a, Region::kEyes) + count(a, Region::kNeck), 0) << annotation_to_json(a);
  }
}

// A brow raise, five still seconds, then a brow lowering: the lowering starts where the brows go down
// (8 s), not where the raise let go (3 s). The onset is the fastest frame of the rise, and the
// region's velocity also carries the raise's fall; searched from the last still frame before the
// rise (annotator version 3), not from the lowest AU anywhere before it, the two no longer mix
// (the hand-written round trip's "lower strongly" at 13.5 s read as one lowering from 3 s to 18 s).
TEST_F(PlantedMotion, ARiseStartsAfterTheStillStretchBeforeIt) {
  auto m = blank(12.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double s = t / kFps;
    expr(m, t, brow_up) = 0.9f * envelope(s, 1.0, 3.0, 0.2);  // lets go fast ...
    expr(m, t, brow_down_l) = expr(m, t, brow_down_r) = 0.6f * envelope(s, 8.0, 10.0, 0.6);  // ... lowers slowly
  }
  const auto a = annotate_motion(*head, m, {});
  const auto brows = in_region(a, Region::kEyebrows);
  ASSERT_EQ(brows.size(), 2u) << annotation_to_json(a);
  EXPECT_EQ(brows[1]->meaning.kinds, std::vector<MotionKind>{MotionKind::kBrowLower}) << annotation_to_json(a);
  EXPECT_NEAR(brows[1]->subtitle.start, 8.0, 0.2) << annotation_to_json(a);
  EXPECT_NEAR(brows[1]->subtitle.end, 10.0, 0.2) << annotation_to_json(a);
}

TEST_F(PlantedMotion, EyeClosureKeptBlinkDropped) {
  auto m = blank(8.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    float w = envelope(t / kFps, 2.0, 3.0, 0.1) + envelope(t / kFps, 5.0, 5.2, 0.08);
    expr(m, t, blink_l) = w;
    expr(m, t, blink_r) = w;
  }
  auto a = annotate_motion(*head, m, {});
  ASSERT_EQ(count(a, Region::kEyes), 1) << annotation_to_json(a);
  const auto* e = find(a, Region::kEyes);
  EXPECT_EQ(e->meaning.kinds, std::vector<MotionKind>{MotionKind::kEyeClose});
  EXPECT_NEAR(e->subtitle.start, 2.0, 0.15);
  EXPECT_NEAR(e->subtitle.end, 3.0, 0.15);
}

TEST_F(PlantedMotion, HeadTurnAndSwayKeptNodDropped) {
  auto m = blank(16.0);
  const float deg = static_cast<float>(M_PI / 180.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    double s = t / kFps;
    float yaw = 25.0f * envelope(s, 2.0, 4.0, 0.3);                                      // turn to the singer's left
    if (s >= 7.0 && s <= 10.0) yaw += 12.0f * static_cast<float>(std::sin(2 * M_PI * 2.0 * (s - 7.0)));  // sway, 2 Hz
    float pitch = 6.0f * envelope(s, 12.0, 13.0, 0.3);                                   // small nod: dropped
    m.neck_pose[3 * t + 0] = pitch * deg;
    m.neck_pose[3 * t + 1] = yaw * deg;
  }
  auto a = annotate_motion(*head, m, {});
  ASSERT_EQ(count(a, Region::kNeck), 2) << annotation_to_json(a);
  const auto neck = in_region(a, Region::kNeck);
  EXPECT_EQ(neck[0]->meaning.kinds, std::vector<MotionKind>{MotionKind::kTurnLeft});
  EXPECT_NEAR(neck[0]->subtitle.start, 2.0, 0.15);
  EXPECT_NEAR(neck[0]->subtitle.end, 4.0, 0.15);
  EXPECT_EQ(neck[1]->meaning.kinds, std::vector<MotionKind>{MotionKind::kSway});
  EXPECT_NEAR(neck[1]->subtitle.start, 7.0, 0.15);
  EXPECT_NEAR(neck[1]->subtitle.end, 10.0, 0.15);
  // Neck pose moves no face vertex relative to the head: nothing else is annotated.
  EXPECT_EQ(a.events.size(), 2u) << annotation_to_json(a);
}

// Actions on different axes share a subtitle only while they overlap for half of the shorter one:
// a tilt that the next sway overlaps by 0.3 s is a transition (two subtitles); a tilt held during
// a sway is one compound subtitle over both.
TEST_F(PlantedMotion, ATiltIntoASwayIsTwoSubtitlesATiltDuringOneIsOne) {
  auto m = blank(24.0);
  const float deg = static_cast<float>(M_PI / 180.0);
  auto sway = [](double s, double a, double b) {  // 15 degrees at 1.2 Hz between a and b
    return s >= a && s <= b ? 15.0 * std::sin(2 * M_PI * 1.2 * (s - a)) : 0.0;
  };
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double s = t / kFps;
    const double roll = 15.0 * envelope(s, 2.0, 4.0, 0.3) - 15.0 * envelope(s, 17.0, 19.0, 0.3);
    m.neck_pose[3 * t + 1] = static_cast<float>(sway(s, 3.7, 9.0) + sway(s, 15.0, 21.0)) * deg;
    m.neck_pose[3 * t + 2] = static_cast<float>(roll) * deg;
  }
  const auto a = annotate_motion(*head, m, {});
  const auto neck = in_region(a, Region::kNeck);
  ASSERT_EQ(neck.size(), 3u) << annotation_to_json(a);
  EXPECT_EQ(neck[0]->meaning.kinds, std::vector<MotionKind>{MotionKind::kTiltRight});
  EXPECT_NEAR(neck[0]->subtitle.start, 2.0, 0.15);
  EXPECT_NEAR(neck[0]->subtitle.end, 3.7, 0.15);  // ends where the sway starts
  EXPECT_EQ(neck[1]->meaning.kinds, std::vector<MotionKind>{MotionKind::kSway});
  EXPECT_NEAR(neck[1]->subtitle.start, 3.7, 0.15);
  EXPECT_NEAR(neck[1]->subtitle.end, 9.0, 0.25);
  EXPECT_EQ(neck[2]->meaning.kinds, (std::vector<MotionKind>{MotionKind::kSway, MotionKind::kTiltLeft}));
  EXPECT_NEAR(neck[2]->subtitle.start, 15.0, 0.25);
  EXPECT_NEAR(neck[2]->subtitle.end, 21.0, 0.25);
}

TEST_F(PlantedMotion, SmileWhileSingingVersusClosedLips) {
  auto m = blank(9.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    double s = t / kFps;
    float w = 0.8f * (envelope(s, 1.0, 3.0, 0.3) + envelope(s, 5.0, 7.0, 0.3));
    smile(m, t, w);
    if (s > 0.8 && s < 3.2) m.jaw_pose[3 * t] = 0.12f + 0.08f * static_cast<float>(std::sin(2 * M_PI * 3.0 * s));  // singing
  }
  auto a = annotate_motion(*head, m, {});
  const auto mouth = in_region(a, Region::kMouth);
  ASSERT_EQ(mouth.size(), 2u) << annotation_to_json(a);
  EXPECT_EQ(mouth[0]->meaning.kinds, std::vector<MotionKind>{MotionKind::kSmileSinging}) << annotation_to_json(a);
  EXPECT_EQ(mouth[1]->meaning.kinds, std::vector<MotionKind>{MotionKind::kSmileClosed}) << annotation_to_json(a);
  EXPECT_EQ(mouth[1]->meaning.intensity, MotionIntensity::kStrongly);
  EXPECT_NEAR(mouth[1]->subtitle.start, 5.0, 0.15);
  EXPECT_NEAR(mouth[1]->subtitle.end, 7.0, 0.15);
}

// The jaw's own geometry is no expression: singing alone (a jaw opening 0-0.3 rad at 3 Hz, wider than
// the corpus sings) gives no mouth event, and a smile held while singing reads the weight drawn (0.8:
// strongly, 0.35: slightly), not that weight plus whatever the syllable under its peak opens. Measured
// against the neutral face, a 0.2 rad opening alone read as a fifth of a full smile.
TEST_F(PlantedMotion, SingingIsNoSmileAndASmileWhileSingingKeepsItsIntensity) {
  auto m = blank(12.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double s = t / kFps;
    const float w = 0.8f * envelope(s, 5.0, 7.0, 0.3) + 0.35f * envelope(s, 9.0, 11.0, 0.3);
    smile(m, t, w);
    m.jaw_pose[3 * t] = 0.15f - 0.15f * static_cast<float>(std::cos(2 * M_PI * 3.0 * s));  // singing throughout
  }
  const auto a = annotate_motion(*head, m, {});
  const auto mouth = in_region(a, Region::kMouth);
  ASSERT_EQ(mouth.size(), 2u) << annotation_to_json(a);
  EXPECT_NEAR(mouth[0]->subtitle.start, 5.0, 0.2) << annotation_to_json(a);
  EXPECT_EQ(mouth[0]->meaning.intensity, MotionIntensity::kStrongly) << annotation_to_json(a);
  EXPECT_NEAR(mouth[1]->subtitle.start, 9.0, 0.2) << annotation_to_json(a);
  EXPECT_EQ(mouth[1]->meaning.intensity, MotionIntensity::kSlightly) << annotation_to_json(a);
  for (const auto* e : mouth) EXPECT_EQ(e->meaning.kinds, std::vector<MotionKind>{MotionKind::kSmileSinging});
}

// A lip twitch (a smile up and down within a tenth of a second) while singing, then a held smile: the twitch is
// too brief for a subtitle (the validator's 0.2 s for the mouth), so it is no event, and what the
// annotator writes passes its own validator.
TEST_F(PlantedMotion, ATwitchTooBriefForASubtitleIsNoEvent) {
  auto m = blank(6.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    const double s = t / kFps;
    const float w = 0.9f * envelope(s, 1.0, 1.1, 0.1) + 0.8f * envelope(s, 3.0, 4.5, 0.3);
    smile(m, t, w);
    m.jaw_pose[3 * t] = 0.12f + 0.08f * static_cast<float>(std::sin(2 * M_PI * 3.0 * s));  // singing throughout
  }
  const auto a = annotate_motion(*head, m, {});
  ASSERT_EQ(count(a, Region::kMouth), 1) << annotation_to_json(a);
  EXPECT_NEAR(find(a, Region::kMouth)->subtitle.start, 3.0, 0.15) << annotation_to_json(a);
  ValidationRules rules;
  rules.duration = m.duration();
  EXPECT_TRUE(validate_subtitles(a.subtitles(), rules).empty()) << annotation_to_json(a);
}

TEST_F(PlantedMotion, CommandOutputPassesValidatorAndFfmpeg) {
  auto dir = test::scratch_dir("annotate-cli");
  auto m = blank(10.0);
  for (std::size_t t = 0; t < m.frames(); ++t) {
    expr(m, t, brow_up) = 0.8f * envelope(t / kFps, 1.0, 2.0, 0.3);
    float w = envelope(t / kFps, 3.0, 4.5, 0.1);
    expr(m, t, blink_l) = w;
    expr(m, t, blink_r) = w;
    m.neck_pose[3 * t + 2] = static_cast<float>(20.0 * M_PI / 180.0) * envelope(t / kFps, 2.0, 4.5, 0.3);
  }
  write_motion(dir / "m.npz", m);
  auto r = test::run_think2sing("annotate " + (dir / "m.npz").string() + " -o " + (dir / "subs.srt").string() + " --json " +
                                (dir / "events.json").string() + " --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto subs = load_motion_subtitles(dir / "subs.srt");
  EXPECT_EQ(subs.size(), 3u) << test::read_file(dir / "subs.srt");
  ValidationRules rules;
  rules.duration = m.duration();
  EXPECT_TRUE(validate_subtitles(subs, rules).empty());
  auto ff = test::run_command("ffmpeg -nostdin -v error -i " + (dir / "subs.srt").string() + " -map 0 -c:s ass -f null -");
  EXPECT_EQ(ff.exit_code, 0) << ff.output;
  EXPECT_EQ(ff.output, "");
  EXPECT_NE(test::read_file(dir / "events.json").find("\"au_change\""), std::string::npos);
  // --canonical: the same input always gives the canonical synonyms.
  r = test::run_think2sing("annotate " + (dir / "m.npz").string() + " -o " + (dir / "canon.srt").string() + " --canonical");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto canon = test::read_file(dir / "canon.srt");
  EXPECT_NE(canon.find("eyebrows: raise strongly"), std::string::npos) << canon;
  EXPECT_NE(canon.find("eyes: The eyes close."), std::string::npos) << canon;
  EXPECT_NE(canon.find("neck: The head tilts right"), std::string::npos) << canon;
}

}  // namespace
}  // namespace t2s
