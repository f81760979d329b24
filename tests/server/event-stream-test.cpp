// Server-sent events: numbered, kept for readers that reconnect, formatted per the HTML spec.
#include <gtest/gtest.h>

#include <thread>

#include "think2sing/server/event-stream.h"

namespace t2s {
namespace {
using namespace std::chrono_literals;

TEST(EventStream, ReadersGetEverythingAfterTheirLastId) {
  EventStream s;
  s.publish("state", {{"run", 1}, {"state", "queued"}});
  s.publish("progress", {{"run", 1}, {"step", 3}});
  auto all = s.wait_after(0, 0ms);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, 1u);
  EXPECT_EQ(all[1].type, "progress");
  auto rest = s.wait_after(1, 0ms);
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest[0].data["step"], 3);
  EXPECT_TRUE(s.wait_after(2, 10ms).empty());
}

TEST(EventStream, AWaitingReaderWakesOnPublishAndOnClose) {
  EventStream s;
  std::thread writer([&] {
    std::this_thread::sleep_for(20ms);
    s.publish("state", {{"run", 2}});
  });
  auto got = s.wait_after(0, 10s);
  writer.join();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data["run"], 2);
  std::thread closer([&] {
    std::this_thread::sleep_for(20ms);
    s.close();
  });
  EXPECT_TRUE(s.wait_after(1, 10s).empty());
  closer.join();
  EXPECT_TRUE(s.closed());
}

TEST(EventStream, KeepsTheNewestEvents) {
  EventStream s;
  for (std::size_t i = 0; i < EventStream::kKeptEvents + 10; ++i) s.publish("progress", {{"i", i}});
  auto kept = s.wait_after(0, 0ms);
  ASSERT_EQ(kept.size(), EventStream::kKeptEvents);
  EXPECT_EQ(kept.front().id, 11u);
}

TEST(EventStream, WireFormatIsOneDataLine) {
  const std::string text = format_server_event({7, "state", {{"error", "error: line one\nline two"}}});
  EXPECT_EQ(text, "id: 7\nevent: state\ndata: {\"error\":\"error: line one\\nline two\"}\n\n");
}

}  // namespace
}  // namespace t2s
