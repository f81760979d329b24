#include <gtest/gtest.h>

#include <filesystem>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/progress.h"
#include "test-support.h"

namespace t2s {
namespace {

TEST(Errors, ExitCodes) {
  EXPECT_EQ(UserError("x").exit_code(), 2);
  EXPECT_EQ(InputError("a.wav", "file is empty").exit_code(), 2);
  EXPECT_STREQ(InputError("a.wav", "file is empty").what(), "cannot read 'a.wav': file is empty");
  EXPECT_EQ(InternalError("x").exit_code(), 1);
}

TEST(AtomicFile, CommitRenamesAndAbandonLeavesNothing) {
  auto dir = test::scratch_dir("atomic");
  {
    AtomicFile f(dir / "out.txt");
    f.stream() << "partial";
    EXPECT_TRUE(std::filesystem::exists(f.temp_path()));
    EXPECT_FALSE(std::filesystem::exists(dir / "out.txt"));
    // destroyed without commit: a failed run
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  write_file_atomic(dir / "out.txt", "complete");
  EXPECT_EQ(test::read_file(dir / "out.txt"), "complete");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  EXPECT_THROW(write_file_atomic(dir / "no-such-dir" / "x.txt", "x"), UserError);
}

TEST(AtomicFile, PendingTempFilesCanBeRemoved) {
  auto dir = test::scratch_dir("atomic-signal");
  AtomicFile f(dir / "out.bin");
  f.stream() << "half written";
  f.stream().flush();
  remove_pending_temp_files();  // what the SIGINT/SIGTERM handler does
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Progress, SliceMapsIntoParentRange) {
  std::vector<std::pair<std::int64_t, std::int64_t>> seen;
  Progress parent([&](std::int64_t s, std::int64_t t, std::string_view) { seen.emplace_back(s, t); });
  auto child = parent.slice(50, 50, 100);
  child(0, 10);
  child(5, 10);
  child(10, 10);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].first, 50);
  EXPECT_EQ(seen[0].second, 100);
  EXPECT_EQ(seen[1].first, 75);
  EXPECT_EQ(seen[2].first, 100);
  Progress none;
  none(1, 2);  // a null progress is a no-op
  EXPECT_FALSE(static_cast<bool>(none.slice(0, 1, 1)));
}

}  // namespace
}  // namespace t2s
