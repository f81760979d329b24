#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "think2sing/core/parallel.h"

namespace t2s {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceOnTheWorkersAsked) {
  constexpr std::size_t kCount = 1000;
  std::vector<std::atomic<int>> runs(kCount);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::set<int> workers;
  const auto caller = std::this_thread::get_id();
  bool worker0_is_caller = true;
  parallel_for(kCount, 3, [&](std::size_t i, int worker) {
    ++runs[i];
    std::lock_guard lock(mutex);
    threads.insert(std::this_thread::get_id());
    workers.insert(worker);
    if (worker == 0 && std::this_thread::get_id() != caller) worker0_is_caller = false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));  // lets every thread get a share
  });
  for (std::size_t i = 0; i < kCount; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
  EXPECT_TRUE(worker0_is_caller);
  EXPECT_LE(threads.size(), 3u);
  EXPECT_GE(threads.size(), 2u);
  for (int w : workers) EXPECT_TRUE(w >= 0 && w < 3) << w;
}

TEST(ParallelFor, NeverStartsMoreThreadsThanTasks) {
  std::mutex mutex;
  std::set<std::thread::id> threads;
  parallel_for(2, 16, [&](std::size_t, int worker) {
    EXPECT_LT(worker, 2);
    std::lock_guard lock(mutex);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_LE(threads.size(), 2u);
  int calls = 0;
  parallel_for(0, 4, [&](std::size_t, int) { ++calls; });
  EXPECT_EQ(calls, 0);
  parallel_for(5, 0, [&](std::size_t, int worker) { calls += 1 + worker; });  // 0 workers: the caller alone
  EXPECT_EQ(calls, 5);
}

// On the caller alone the hand-out stops right after the failing task; with more workers every
// index handed out before it still ran (how many after it depends on the scheduler: not asserted).
TEST(ParallelFor, TheFirstFailureStopsTheHandOutAndIsRethrown) {
  for (int workers : {1, 2, 3}) {
    constexpr std::size_t kCount = 100000;
    std::vector<std::atomic<int>> runs(kCount);
    try {
      parallel_for(kCount, workers, [&](std::size_t i, int) {
        ++runs[i];
        if (i == 10) throw std::runtime_error("clip 10 is bad");
      });
      FAIL() << "no exception with " << workers << " workers";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "clip 10 is bad");
    }
    for (std::size_t i = 0; i <= 10; ++i) EXPECT_EQ(runs[i].load(), 1) << i << " with " << workers << " workers";
    std::size_t ran = 0;
    for (const auto& r : runs) ran += static_cast<std::size_t>(r.load());
    if (workers == 1) {
      EXPECT_EQ(ran, 11u);
    }
  }
}

TEST(ParallelFor, WorkerCountIsTheRequestOrTheCores) {
  EXPECT_EQ(resolve_worker_count(3), 3);
  EXPECT_GE(resolve_worker_count(0), 1);
  EXPECT_EQ(resolve_worker_count(-2), resolve_worker_count(0));
}

}  // namespace
}  // namespace t2s
