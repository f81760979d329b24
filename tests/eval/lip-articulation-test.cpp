#include "think2sing/eval/lip-articulation.h"

#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/head/head-model.h"

namespace t2s {
namespace {

TEST(PhoneLabels, HtsAndSecondsAndErrors) {
  const auto hts = parse_phone_labels(
      "0 12000000 s@xx^xx-sil+pau=h_xx\n12000000 22550000 x@sil^pau-m+a=r\n22550000 23800000 a\n", "x.lab", 0.5);
  ASSERT_EQ(hts.size(), 3u);
  EXPECT_EQ(hts[0].phone, "sil");
  EXPECT_EQ(hts[1].phone, "m");
  EXPECT_NEAR(hts[1].start, 1.2 - 0.5, 1e-9);
  EXPECT_NEAR(hts[2].end, 2.38 - 0.5, 1e-9);
  const auto sec = parse_phone_labels("# comment\n\n0.10 0.25 AA1\n0.25 0.3 \xC9\x94\n", "x.phones");
  ASSERT_EQ(sec.size(), 2u);
  EXPECT_EQ(phone_class(sec[0].phone), PhoneClass::kOpen);
  EXPECT_EQ(phone_class(sec[1].phone), PhoneClass::kMidRounded);
  EXPECT_EQ(phone_class("pau"), PhoneClass::kSilence);
  EXPECT_EQ(phone_class("b"), PhoneClass::kBilabial);
  EXPECT_EQ(phone_class("U"), PhoneClass::kCloseRounded);
  EXPECT_EQ(phone_class("cl"), PhoneClass::kConsonant);
  EXPECT_THROW(parse_phone_labels("0.1 0.2\n", "bad.phones"), InputError);
  EXPECT_THROW(parse_phone_labels("0.1 x a\n", "bad.phones"), InputError);
  EXPECT_THROW(parse_phone_labels("0.3 0.2 a\n", "bad.phones"), InputError);
}

// 2 s at 30 fps of "m a m i m u m o": each phone 0.25 s.
std::vector<LabelledPhone> phones() {
  std::vector<LabelledPhone> p;
  const char* seq[] = {"m", "a", "m", "i", "m", "u", "m", "o"};
  for (int i = 0; i < 8; ++i) p.push_back({0.25 * i, 0.25 * (i + 1), seq[i]});
  return p;
}

MotionSequence still(float jaw_open) {
  auto head = load_head_model("t2s-head-v1");
  MotionSequence m = MotionSequence::zeros(60, head->num_expressions(), 30.0f, head->id());
  m.expression_names = head->expression_names();
  for (std::size_t k = 0; k < m.frames(); ++k) m.jaw_pose[3 * k] = jaw_open * kLiveLinkJawOpenRadians;
  return m;
}

TEST(LipMetrics, AConstantMouthFailsAndASingingOnePasses) {
  const LipMetrics flat = lip_metrics(still(0.3f), phones());
  EXPECT_EQ(flat.bilabials, 4);
  EXPECT_EQ(flat.closed, 0);
  EXPECT_NEAR(flat.open_close, 1.0, 1e-3);
  EXPECT_NEAR(flat.aperture_r, 0.0, 1e-9);
  // now sing it: closures on /m/, open /a/, rounded /u o/
  MotionSequence m = still(0.0f);
  const std::size_t E = m.num_expressions;
  auto ch = [&](const char* n) { return static_cast<std::size_t>(m.expression_index(n)); };
  const auto p = phones();
  for (std::size_t k = 0; k < m.frames(); ++k) {
    const double t = double(k) / m.fps;
    const std::string& ph = p[std::min<std::size_t>(7, static_cast<std::size_t>(t / 0.25))].phone;
    const float open = ph == "a" ? 0.7f : ph == "o" ? 0.5f : ph == "m" ? 0.1f : 0.3f;
    m.jaw_pose[3 * k] = open * kLiveLinkJawOpenRadians;
    if (ph == "m") m.expression[k * E + ch("mouthClose")] = 0.1f;
    if (ph == "u" || ph == "o") m.expression[k * E + ch("mouthPucker")] = 0.6f;
  }
  const LipMetrics sung = lip_metrics(m, p);
  EXPECT_EQ(sung.closed, 4);
  EXPECT_DOUBLE_EQ(sung.bilabial_closure, 1.0);
  EXPECT_GT(sung.rounded_spread, 100.0);
  EXPECT_GT(sung.open_close, 2.0);
  EXPECT_GT(sung.aperture_r, 0.8);
  MotionSequence flame = still(0.3f);
  flame.expression_names.clear();
  EXPECT_THROW(lip_metrics(flame, p), UserError);
}

}  // namespace
}  // namespace t2s
