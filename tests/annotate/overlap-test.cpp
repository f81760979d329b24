// Overlapping events of one region (annotate/event-detectors.h, resolve_overlaps): the stronger keeps its
// frames, a weaker one keeps the frames it has alone when they are at least half of it. The case that
// motivated it: a model's smile rising while its frown lets go overlapped the frown's last 0.3 s, and
// the smile (the weaker) vanished from the annotation although it was drawn at 0.85.
#include <gtest/gtest.h>

#include "annotate/event-detectors.h"

namespace t2s {
namespace {
using annotate_detail::FrameEvent;
using annotate_detail::resolve_overlaps;

FrameEvent event(Region region, MotionKind kind, int begin, int end, double strength) {
  FrameEvent e;
  e.begin = begin;
  e.end = end;
  e.meaning.region = region;
  e.meaning.kinds = {kind};
  e.strength = strength;
  return e;
}

TEST(ResolveOverlaps, AWeakerEventOverlappingAtAnEdgeKeepsTheFramesItHasAlone) {
  const auto out = resolve_overlaps({event(Region::kMouth, MotionKind::kSmileSinging, 90, 180, 0.80),
                                     event(Region::kMouth, MotionKind::kFrown, 30, 99, 0.85)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].meaning.kinds, std::vector<MotionKind>{MotionKind::kFrown});
  EXPECT_EQ(out[0].begin, 30);
  EXPECT_EQ(out[0].end, 99);
  EXPECT_FALSE(out[0].measurements.contains("trimmed_frames"));
  // The smile starts the frame after the frown's last.
  EXPECT_EQ(out[1].begin, 100);
  EXPECT_EQ(out[1].end, 180);
  EXPECT_EQ(out[1].measurements.at("trimmed_frames"), 10);
}

TEST(ResolveOverlaps, AnEventMostlyCoveredGoesAndOneCutInTwoKeepsItsLongerSide) {
  const auto covered = resolve_overlaps({event(Region::kEyebrows, MotionKind::kBrowRaise, 10, 40, 0.9),
                                         event(Region::kEyebrows, MotionKind::kBrowLower, 20, 50, 0.3)});
  ASSERT_EQ(covered.size(), 1u);  // 9 of its 31 frames alone: less than half
  EXPECT_EQ(covered[0].meaning.kinds, std::vector<MotionKind>{MotionKind::kBrowRaise});

  const auto cut = resolve_overlaps({event(Region::kMouth, MotionKind::kFrown, 40, 45, 0.9),
                                     event(Region::kMouth, MotionKind::kSmileClosed, 30, 70, 0.5)});
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[1].begin, 46);  // 30-39 (10 frames) or 46-70 (25 of 41): the longer
  EXPECT_EQ(cut[1].end, 70);
}

TEST(ResolveOverlaps, SharingAnEndFrameOrAnotherRegionIsNoOverlap) {
  const auto out = resolve_overlaps({event(Region::kMouth, MotionKind::kFrown, 30, 60, 0.9),
                                     event(Region::kMouth, MotionKind::kSmileClosed, 60, 90, 0.5),
                                     event(Region::kEyebrows, MotionKind::kBrowRaise, 35, 55, 0.2)});
  ASSERT_EQ(out.size(), 3u);
  for (const auto& e : out) EXPECT_FALSE(e.measurements.contains("trimmed_frames"));
  EXPECT_EQ(out[2].begin, 60);
}

}  // namespace
}  // namespace t2s
